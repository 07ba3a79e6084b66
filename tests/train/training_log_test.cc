#include "posesynth/train/training_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

namespace posesynth {
namespace {

TEST(TrainingLogTest, CsvHasOneRowPerStepAndEmptyUnvalidatedCells) {
  const std::string path =
      ::testing::TempDir() + "/log_" + std::to_string(getpid()) + ".csv";
  WriteTrainingLogCsv(path, {{0, 1.5, 2.5, 0.25, 0.1, -1.0, 3.0},
                             {1, 1.0, 3.0, 0.5, 0.1, 40.0, 4.0}});
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(),
            "step,energy_ground_truth,mean_sample_energy,acceptance_rate,"
            "learning_rate,validation_accuracy_percent,seconds\n"
            "0,1.5,2.5,0.25,0.1,,3\n"
            "1,1,3,0.5,0.1,40,4\n");
}

TEST(TrainingLogTest, PlotIsAReadablePng) {
  const std::string path =
      ::testing::TempDir() + "/log_" + std::to_string(getpid()) + ".png";
  std::vector<TrainingLogRow> log;
  for (int step = 0; step < 10; ++step) {
    log.push_back({step, 1.0 - 0.1 * step, 1.0, 0.3, 0.1,
                   step % 5 == 4 ? 10.0 * step : -1.0, 1.0});
  }
  WriteTrainingLogPlot(path, log);
  const cv::Mat image = cv::imread(path);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 900);
  EXPECT_EQ(image.rows, 600);
  // Something was drawn besides the white background.
  EXPECT_LT(cv::mean(image)[0], 254.0);
}

}  // namespace
}  // namespace posesynth

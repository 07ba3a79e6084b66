#include "posesynth/train/training_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

namespace posesynth {
namespace {

TrainingLogRow Row(int step, double energy_ground_truth, double validation) {
  TrainingLogRow row;
  row.step = step;
  row.energy_ground_truth = energy_ground_truth;
  row.mean_sample_energy = 2.5;
  row.min_sample_energy = 2.0;
  row.acceptance_rate = 0.25;
  row.learning_rate = 0.1;
  row.validation_accuracy = validation;
  row.validation_instances = validation >= 0.0 ? 50 : 0;
  row.seconds = 3.0;
  row.saturated_share = {0.5, 0, 0, 0, 0, 0.125};
  row.gradient_norm = {1, 2, 3, 4, 5, 6, 7};
  row.step_norm = {0.5, 0, 0, 0, 0, 0, 0.25};
  return row;
}

TEST(TrainingLogTest, CsvHasOneRowPerStepAndEmptyUnvalidatedCells) {
  const std::string path =
      ::testing::TempDir() + "/log_" + std::to_string(getpid()) + ".csv";
  TrainingLogRow with_negatives = Row(1, 1.0, 40.0);
  with_negatives.search_truth_share = 0.75;
  with_negatives.chain_start_rotation_deg = 120;
  with_negatives.chain_start_translation_mm = 35;
  with_negatives.chain_rotation_deg = 4.5;
  with_negatives.chain_translation_mm = 12;
  WriteTrainingLogCsv(path, {Row(0, 1.5, -1.0), with_negatives});
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(),
            "step,energy_ground_truth,mean_sample_energy,min_sample_energy,"
            "acceptance_rate,learning_rate,validation_accuracy_percent,"
            "validation_instances,saturated_C1,saturated_C2,saturated_C3,"
            "saturated_C4,saturated_F1,saturated_F2,gradient_norm_C1,"
            "gradient_norm_C2,gradient_norm_C3,gradient_norm_C4,"
            "gradient_norm_F1,gradient_norm_F2,gradient_norm_F3,step_norm_C1,"
            "step_norm_C2,step_norm_C3,step_norm_C4,step_norm_F1,step_norm_F2,"
            "step_norm_F3,search_truth_share,chain_start_rotation_deg,"
            "chain_start_translation_mm,chain_rotation_deg,"
            "chain_translation_mm,seconds\n"
            "0,1.5,2.5,2,0.25,0.1,,,0.5,0,0,0,0,0.125,1,2,3,4,5,6,7,0.5,0,0,0,"
            "0,0,0.25,,,,,,3\n"
            "1,1,2.5,2,0.25,0.1,40,50,0.5,0,0,0,0,0.125,1,2,3,4,5,6,7,0.5,0,0,"
            "0,0,0,0.25,0.75,120,35,4.5,12,3\n");
  std::remove(path.c_str());
}

TEST(TrainingLogTest, PlotIsAReadablePng) {
  const std::string path =
      ::testing::TempDir() + "/log_" + std::to_string(getpid()) + ".png";
  std::vector<TrainingLogRow> log;
  for (int step = 0; step < 10; ++step) {
    log.push_back(
        Row(step, 1.0 - 0.1 * step, step % 5 == 4 ? 10.0 * step : -1.0));
  }
  WriteTrainingLogPlot(path, log);
  const cv::Mat image = cv::imread(path);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 900);
  EXPECT_EQ(image.rows, 1200);  // four panels
  // Something was drawn besides the white background in every panel.
  for (int panel = 0; panel < 4; ++panel) {
    EXPECT_LT(cv::mean(image.rowRange(300 * panel, 300 * (panel + 1)))[0],
              254.0)
        << panel;
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace posesynth

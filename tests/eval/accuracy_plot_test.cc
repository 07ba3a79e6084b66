#include "posesynth/eval/accuracy_plot.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// Counts pixels of the bar colour in a column band of the plot.
int BarPixels(const cv::Mat& plot, int bin) {
  const int left = 80, right = plot.cols - 30;
  const double width = (right - left) / 10.0;
  const int x = static_cast<int>(left + (bin + 0.5) * width);
  int count = 0;
  for (int y = 0; y < plot.rows; ++y) {
    if (plot.at<cv::Vec3b>(y, x) == cv::Vec3b(190, 120, 40)) ++count;
  }
  return count;
}

TEST(AccuracyPlotTest, BarHeightsFollowThePercentages) {
  EvaluationSummary summary;
  summary.correct_fraction_of_diameter = 0.1;
  summary.by_occlusion[0] = {10, 10};  // 100%
  summary.by_occlusion[1] = {5, 10};   // 50%
  summary.by_occlusion[2] = {0, 4};    // 0%
  summary.all_instances = {15, 24};
  const cv::Mat plot = DrawAccuracyVersusOcclusion(summary);
  ASSERT_EQ(plot.type(), CV_8UC3);
  EXPECT_EQ(plot.cols, 900);
  EXPECT_EQ(plot.rows, 560);
  const int full = BarPixels(plot, 0);
  const int half = BarPixels(plot, 1);
  EXPECT_GT(full, 300);  // the plot area is 560 - 60 - 90 = 410 px high
  EXPECT_NEAR(half, full / 2.0, 8.0);
  EXPECT_LT(BarPixels(plot, 2), 3);
  EXPECT_EQ(BarPixels(plot, 5), 0);  // empty bin: no bar
}

TEST(AccuracyPlotTest, WritesAReadablePng) {
  EvaluationSummary summary;
  summary.by_occlusion[4] = {1, 3};
  const std::string path = ::testing::TempDir() + "/eval_plot/plot.png";
  WriteAccuracyVersusOcclusionPlot(path, summary);
  const cv::Mat read = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(read.empty());
  EXPECT_EQ(read.cols, 900);
  EXPECT_EQ(read.rows, 560);
  EXPECT_THROW(DrawAccuracyVersusOcclusion(summary, 100, 100), Error);
}

}  // namespace
}  // namespace posesynth

#include "posesynth/energy/shifted_depth.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TEST(ShiftedDepthTest, MovesMeasuredPixelsAndKeepsTheUnmeasured) {
  cv::Mat depth(2, 2, CV_32FC1);
  depth.at<float>(0, 0) = 800.0f;
  depth.at<float>(0, 1) = 0.0f;
  depth.at<float>(1, 0) = 1200.5f;
  depth.at<float>(1, 1) = 0.0f;
  const cv::Mat behind = ShiftedDepth(depth, 12.5);
  EXPECT_EQ(behind.at<float>(0, 0), 812.5f);
  EXPECT_EQ(behind.at<float>(0, 1), 0.0f);
  EXPECT_EQ(behind.at<float>(1, 0), 1213.0f);
  EXPECT_EQ(behind.at<float>(1, 1), 0.0f);
  EXPECT_EQ(ShiftedDepth(depth, -100.0).at<float>(0, 0), 700.0f);
  EXPECT_EQ(depth.at<float>(0, 0), 800.0f);  // the input is left alone
  EXPECT_THROW(ShiftedDepth(cv::Mat(2, 2, CV_16UC1), 1.0), Error);
}

}  // namespace
}  // namespace posesynth

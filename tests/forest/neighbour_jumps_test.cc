#include <gtest/gtest.h>

#include <limits>

#include "posesynth/core/error.h"
#include "posesynth/forest/forest_evaluation.h"

namespace posesynth {
namespace {

// A 4x3 ramp: the coordinate of pixel (x, y) is (step_mm x, step_mm y, 0).
cv::Mat Ramp(float step_mm) {
  cv::Mat coordinates(3, 4, CV_32FC3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      coordinates.at<cv::Vec3f>(y, x) = cv::Vec3f(step_mm * x, step_mm * y, 0);
    }
  }
  return coordinates;
}

TEST(NeighbourJumpsTest, SmoothRampHasNoJumpAndCountsEveryPair) {
  const cv::Mat region(3, 4, CV_16UC1, cv::Scalar(1));
  const NeighbourJumps jumps = CountNeighbourJumps(Ramp(2.0f), region, 10.0f);
  // 3 rows of 3 horizontal pairs, 4 columns of 2 vertical ones.
  EXPECT_EQ(jumps.pairs, 9 + 8);
  EXPECT_EQ(jumps.jumps, 0);
  EXPECT_EQ(jumps.Share(), 0.0);
}

TEST(NeighbourJumpsTest, StepsOverTheThresholdAreJumps) {
  const cv::Mat region(3, 4, CV_16UC1, cv::Scalar(1));
  EXPECT_EQ(CountNeighbourJumps(Ramp(11.0f), region, 10.0f).jumps, 17);
  // Exactly at the threshold is not a jump.
  EXPECT_EQ(CountNeighbourJumps(Ramp(10.0f), region, 10.0f).jumps, 0);
}

TEST(NeighbourJumpsTest, MissingCoordinateJumpsToEachNeighbour) {
  const cv::Mat region(3, 4, CV_16UC1, cv::Scalar(1));
  cv::Mat coordinates = Ramp(1.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  coordinates.at<cv::Vec3f>(1, 1) = cv::Vec3f(nan, nan, nan);
  const NeighbourJumps jumps = CountNeighbourJumps(coordinates, region, 10.0f);
  EXPECT_EQ(jumps.pairs, 17);
  EXPECT_EQ(jumps.jumps, 4);  // its left, right, upper and lower pairs
  EXPECT_DOUBLE_EQ(jumps.Share(), 4.0 / 17.0);
}

TEST(NeighbourJumpsTest, OnlyPairsWithinOneLabelCount) {
  // Columns 0-1 are instance 1, column 2 background, column 3 instance 2;
  // coordinates jump everywhere.
  cv::Mat region(3, 4, CV_16UC1, cv::Scalar(1));
  region.col(2).setTo(0);
  region.col(3).setTo(2);
  const NeighbourJumps jumps = CountNeighbourJumps(Ramp(50.0f), region, 10.0f);
  // Instance 1: 3 horizontal + 2 x 2 vertical pairs; instance 2: 2
  // vertical; none across labels or into the background.
  EXPECT_EQ(jumps.pairs, 3 + 4 + 2);
  EXPECT_EQ(jumps.jumps, 9);
}

TEST(NeighbourJumpsTest, EmptyRegionHasShareZero) {
  const cv::Mat region(3, 4, CV_16UC1, cv::Scalar(0));
  const NeighbourJumps jumps = CountNeighbourJumps(Ramp(50.0f), region, 10.0f);
  EXPECT_EQ(jumps.pairs, 0);
  EXPECT_EQ(jumps.Share(), 0.0);
}

TEST(NeighbourJumpsTest, RefusesMismatchedImages) {
  const cv::Mat region(3, 4, CV_16UC1, cv::Scalar(1));
  EXPECT_THROW(CountNeighbourJumps(Ramp(1.0f), cv::Mat(3, 5, CV_16UC1), 10.0f),
               Error);
  EXPECT_THROW(CountNeighbourJumps(Ramp(1.0f), cv::Mat(3, 4, CV_8UC1), 10.0f),
               Error);
  EXPECT_THROW(CountNeighbourJumps(cv::Mat(3, 4, CV_32FC1), region, 10.0f),
               Error);
}

}  // namespace
}  // namespace posesynth

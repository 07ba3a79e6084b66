#include "posesynth/forest/mean_shift.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

TEST(MeanShiftTest, FindsTheLargerOfTwoClusters) {
  Rng rng(1);
  std::vector<Eigen::Vector3f> points;
  const Eigen::Vector3f big(10, 20, 30), small(110, 20, 30);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3f center = (i % 3 == 0) ? small : big;  // 100 vs 200
    points.emplace_back(center.x() + rng.Gaussian(0, 5),
                        center.y() + rng.Gaussian(0, 5),
                        center.z() + rng.Gaussian(0, 5));
  }
  const CoordinateMode mode = FindLargestMode(points, 25.0);
  // The mean of 200 samples of sigma 5 lies within 1.5 mm (4 standard errors
  // of 0.35 mm per axis).
  EXPECT_LT((mode.center_mm - big).norm(), 1.5f);
  EXPECT_GE(mode.support, 190);
  EXPECT_LE(mode.support, 200);
  // RMS distance of an isotropic 3D Gaussian: sigma sqrt(3) = 8.7 mm.
  EXPECT_GT(mode.spread_mm, 7.0f);
  EXPECT_LT(mode.spread_mm, 10.0f);
}

TEST(MeanShiftTest, SinglePointIsItsOwnMode) {
  const CoordinateMode mode = FindLargestMode({Eigen::Vector3f(1, 2, 3)}, 25.0);
  EXPECT_EQ(mode.center_mm, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(mode.support, 1);
  EXPECT_EQ(mode.spread_mm, 0.0f);
}

TEST(MeanShiftTest, RejectsNoPoints) {
  EXPECT_THROW(FindLargestMode({}, 25.0), Error);
}

}  // namespace
}  // namespace posesynth

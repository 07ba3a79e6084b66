#include "posesynth/core/random_rotation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ks_test_util.h"
#include "posesynth/core/pose.h"

namespace posesynth {
namespace {

TEST(RandomRotationTest, IsRotation) {
  Rng rng(2);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
}

// Haar measure on SO(3): the angle has density (1 - cos t) / pi, so its CDF is
// (t - sin t) / pi.
TEST(RandomRotationTest, AngleFollowsHaarDensity) {
  Rng rng(4);
  std::vector<double> angles;
  for (int i = 0; i < 20000; ++i) {
    angles.push_back(
        RotationAngleBetween(RandomRotation(rng), Eigen::Matrix3d::Identity()));
  }
  const double d = testing::KolmogorovSmirnovStatistic(
      angles, [](double t) { return (t - std::sin(t)) / M_PI; });
  EXPECT_LT(d, testing::KolmogorovSmirnovThreshold1Percent(angles.size()));
  // A rotation uniform in angle would fail: the test can tell them apart.
  const double d_wrong = testing::KolmogorovSmirnovStatistic(
      angles, [](double t) { return t / M_PI; });
  EXPECT_GT(d_wrong, 0.1);
}

TEST(RandomRotationTest, AxesAreIsotropic) {
  Rng rng(6);
  Eigen::Vector3d mean_column = Eigen::Vector3d::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) mean_column += RandomRotation(rng).col(2);
  EXPECT_LT((mean_column / n).norm(), 0.03);
}

TEST(RandomRotationTest, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(RandomRotation(a), RandomRotation(b));
  }
}

}  // namespace
}  // namespace posesynth

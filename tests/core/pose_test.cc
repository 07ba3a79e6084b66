#include "posesynth/core/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "posesynth/core/error.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

TEST(PoseTest, CompositionAndInverse) {
  Rng rng(1);
  const Pose a(RandomRotation(rng), Eigen::Vector3d(1, 2, 3));
  const Pose b(RandomRotation(rng), Eigen::Vector3d(-4, 5, 600));
  const Eigen::Vector3d x(10, -20, 30);
  EXPECT_LT(((a * b) * x - a * (b * x)).norm(), 1e-9);
  const Pose identity = a * a.Inverse();
  EXPECT_LT((identity.rotation() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT(identity.translation_mm().norm(), 1e-12);
}

TEST(PoseTest, BopRoundTripIsRowMajor) {
  const std::array<double, 9> R = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  const Pose pose = Pose::FromBop(R, {1, 2, 3});
  EXPECT_DOUBLE_EQ(pose.rotation()(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(pose.rotation()(1, 0), 1.0);
  const auto back = pose.BopRotation();
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(back[i], R[i], 1e-12);
  EXPECT_DOUBLE_EQ(pose.BopTranslationMm()[2], 3.0);
}

TEST(PoseTest, RejectsNanAndNonRotations) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Pose::FromBop({1, 0, 0, 0, 1, 0, 0, 0, nan}, {0, 0, 0}), Error);
  EXPECT_THROW(Pose::FromBop({1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, nan, 0}), Error);
  EXPECT_THROW(Pose::FromBop({2, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}), Error);
  EXPECT_THROW(Pose::FromBop({-1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}), Error);
}

TEST(PoseTest, FromBopReorthonormalisesAnnotationRoundOff) {
  // LM-O scene 2, image 8, object 8: |R^T R - I| = 1.9e-3 in the file.
  const Pose pose = Pose::FromBop(
      {0.998, 0.002, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}, {0, 0, 500});
  const Eigen::Matrix3d& R = pose.rotation();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(PoseTest, RotationAngleBetween) {
  const Pose a = Pose::FromBop({1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0});
  const Pose b = Pose::FromBop({0, -1, 0, 1, 0, 0, 0, 0, 1}, {0, 0, 0});
  EXPECT_NEAR(RotationAngleBetween(a.rotation(), b.rotation()), M_PI / 2,
              1e-12);
}

}  // namespace
}  // namespace posesynth

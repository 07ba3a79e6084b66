#include "posesynth/core/se3.h"

#include <gtest/gtest.h>

#include <cmath>

#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

Eigen::Vector3d RandomUnitVector(Rng& rng) {
  Eigen::Vector3d v(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  return v.normalized();
}

TEST(SO3Test, ExpIsRotationAndMatchesRodriguesForQuarterTurn) {
  const Eigen::Matrix3d R = SO3Exp(Eigen::Vector3d(0, 0, M_PI / 2));
  Eigen::Matrix3d expected;
  expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_LT((R - expected).norm(), 1e-12);
}

TEST(SO3Test, LogExpRoundTripAcrossAllAnglesIncludingNearZeroAndPi) {
  Rng rng(7);
  const double angles[] = {0.0,         1e-12,       1e-7, 1e-5,
                           1e-3,        0.5,         2.0,  M_PI - 1e-2,
                           M_PI - 1e-4, M_PI - 1e-7, M_PI};
  for (double angle : angles) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d omega = angle * RandomUnitVector(rng);
      const Eigen::Matrix3d R = SO3Exp(omega);
      const Eigen::Matrix3d R_back = SO3Exp(SO3Log(R));
      EXPECT_LT((R - R_back).norm(), 1e-9) << "angle " << angle;
      EXPECT_NEAR(SO3Log(R).norm(), angle, 1e-9) << "angle " << angle;
      if (angle < M_PI - 1e-3) {
        EXPECT_LT((SO3Log(R) - omega).norm(), 1e-9) << "angle " << angle;
      }
    }
  }
}

TEST(SE3Test, ExpLogRoundTripOnThousandsOfRandomPoses) {
  Rng rng(11);
  for (int i = 0; i < 5000; ++i) {
    Vector6d xi;
    const double angle = (i % 5 == 0)   ? rng.Uniform(0.0, 1e-6)
                         : (i % 5 == 1) ? M_PI - rng.Uniform(0.0, 1e-5)
                                        : rng.Uniform(0.0, M_PI - 1e-3);
    xi.head<3>() = angle * RandomUnitVector(rng);
    for (int k = 3; k < 6; ++k) xi[k] = rng.Uniform(-1000.0, 1000.0);
    const Pose pose = SE3Exp(xi);
    const Pose back = SE3Exp(SE3Log(pose));
    EXPECT_LT((pose.rotation() - back.rotation()).norm(), 1e-9);
    EXPECT_LT((pose.translation_mm() - back.translation_mm()).norm(), 1e-6);
  }
}

TEST(SE3Test, LogOfRandomPosesRoundTrips) {
  Rng rng(13);
  for (int i = 0; i < 2000; ++i) {
    const Pose pose(
        RandomRotation(rng),
        Eigen::Vector3d(rng.Uniform(-500, 500), rng.Uniform(-500, 500),
                        rng.Uniform(300, 1500)));
    const Pose back = SE3Exp(SE3Log(pose));
    EXPECT_LT((pose.rotation() - back.rotation()).norm(), 1e-9);
    EXPECT_LT((pose.translation_mm() - back.translation_mm()).norm(), 1e-6);
  }
}

TEST(SE3Test, PureTranslationHasIdentityV) {
  Vector6d xi;
  xi << 0, 0, 0, 10, -20, 30;
  const Pose pose = SE3Exp(xi);
  EXPECT_LT((pose.translation_mm() - Eigen::Vector3d(10, -20, 30)).norm(),
            1e-12);
}

TEST(InterpolatePoseTest, LiesOnTheGeodesicAndTheStraightLine) {
  const Pose from(SO3Exp(Eigen::Vector3d(0.2, 0.1, -0.4)),
                  Eigen::Vector3d(5, -3, 700));
  const Pose to(SO3Exp(Eigen::Vector3d(0.0, 0.9, 0.3)),
                Eigen::Vector3d(25, 7, 740));
  const Pose mid = InterpolatePose(from, to, 0.25);
  const double whole = RotationAngleBetween(from.rotation(), to.rotation());
  EXPECT_NEAR(RotationAngleBetween(from.rotation(), mid.rotation()),
              0.25 * whole, 1e-9);
  EXPECT_NEAR(RotationAngleBetween(mid.rotation(), to.rotation()), 0.75 * whole,
              1e-9);
  EXPECT_NEAR((mid.translation_mm() - Eigen::Vector3d(10, -0.5, 710)).norm(),
              0.0, 1e-9);
}

}  // namespace
}  // namespace posesynth

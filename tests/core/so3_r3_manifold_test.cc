#include "posesynth/core/so3_r3_manifold.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "posesynth/core/error.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

Pose RandomPose(Rng& rng) {
  return Pose(RandomRotation(rng),
              Eigen::Vector3d(rng.Uniform(-300, 300), rng.Uniform(-300, 300),
                              rng.Uniform(400, 1500)));
}

TEST(So3R3ManifoldTest, SizesAreQuaternionPlusTranslation) {
  So3R3Manifold manifold;
  EXPECT_EQ(manifold.AmbientSize(), kPoseParameterSize);
  EXPECT_EQ(manifold.TangentSize(), kPoseTangentSize);
}

TEST(So3R3ManifoldTest, PlusOfMinusRecoversTarget) {
  So3R3Manifold manifold;
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const PoseParameters x = PoseToParameters(RandomPose(rng));
    const PoseParameters y = PoseToParameters(RandomPose(rng));
    double delta[kPoseTangentSize];
    ASSERT_TRUE(manifold.Minus(y.data(), x.data(), delta));
    PoseParameters y_back;
    ASSERT_TRUE(manifold.Plus(x.data(), delta, y_back.data()));
    const Pose a = PoseFromParameters(y.data());
    const Pose b = PoseFromParameters(y_back.data());
    EXPECT_LT((a.rotation() - b.rotation()).norm(), 1e-9);
    EXPECT_LT((a.translation_mm() - b.translation_mm()).norm(), 1e-9);
  }
}

TEST(So3R3ManifoldTest, QuaternionStaysUnitUnderManyPlusSteps) {
  So3R3Manifold manifold;
  Rng rng(5);
  PoseParameters x = PoseToParameters(RandomPose(rng));
  for (int i = 0; i < 10000; ++i) {
    double delta[kPoseTangentSize];
    for (double& d : delta) d = rng.Gaussian(0.0, 0.3);
    PoseParameters next;
    ASSERT_TRUE(manifold.Plus(x.data(), delta, next.data()));
    x = next;
  }
  EXPECT_NEAR(Eigen::Vector4d(x[0], x[1], x[2], x[3]).norm(), 1.0, 1e-9);
}

TEST(So3R3ManifoldTest, ParametersRoundTripAndRejectZeroQuaternion) {
  Rng rng(9);
  const Pose pose = RandomPose(rng);
  const Pose back = PoseFromParameters(PoseToParameters(pose).data());
  EXPECT_LT((pose.rotation() - back.rotation()).norm(), 1e-12);
  const double zero[kPoseParameterSize] = {0, 0, 0, 0, 1, 2, 3};
  EXPECT_THROW(PoseFromParameters(zero), Error);
}

}  // namespace
}  // namespace posesynth

#include "posesynth/eval/symmetry_transformations.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

bool IsIdentity(const Pose& pose) {
  return (pose.rotation() - Eigen::Matrix3d::Identity()).norm() < 1e-12 &&
         pose.translation_mm().norm() < 1e-12;
}

TEST(SymmetryTransformationsTest, WithoutSymmetriesOnlyTheIdentity) {
  const std::vector<Pose> symmetries = SymmetryTransformations(ModelInfo());
  ASSERT_EQ(symmetries.size(), 1u);
  EXPECT_TRUE(IsIdentity(symmetries[0]));
}

TEST(SymmetryTransformationsTest, DiscreteOnesFollowTheIdentity) {
  ModelInfo info;
  const Pose flip(
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
      Eigen::Vector3d(1, 2, 0));
  info.symmetries_discrete = {flip};
  const std::vector<Pose> symmetries = SymmetryTransformations(info);
  ASSERT_EQ(symmetries.size(), 2u);
  EXPECT_TRUE(IsIdentity(symmetries[0]));
  EXPECT_TRUE(symmetries[1].rotation().isApprox(flip.rotation(), 1e-12));
  EXPECT_TRUE(symmetries[1].translation_mm().isApprox(flip.translation_mm()));
}

// The toolkit's step count: ceil(pi / max_sym_disc_step), 315 for 0.01.
TEST(SymmetryTransformationsTest, ContinuousOnesAreDiscretisedAsTheToolkit) {
  ModelInfo info;
  ContinuousSymmetry symmetry;
  symmetry.axis = Eigen::Vector3d(0, 0, 2);  // not normalised in the file
  symmetry.offset_mm = Eigen::Vector3d(10, -5, 3);
  info.symmetries_continuous = {symmetry};

  const std::vector<Pose> symmetries = SymmetryTransformations(info);
  ASSERT_EQ(symmetries.size(), 315u);
  EXPECT_TRUE(IsIdentity(symmetries[0]));
  const double step_rad = 2.0 * M_PI / 315.0;
  for (size_t k = 0; k < symmetries.size(); ++k) {
    const Eigen::AngleAxisd expected(k * step_rad, Eigen::Vector3d::UnitZ());
    EXPECT_TRUE(
        symmetries[k].rotation().isApprox(expected.toRotationMatrix(), 1e-12))
        << k;
    // Points on the axis stay where they are: t = o - R o.
    for (double s : {-20.0, 0.0, 35.0}) {
      const Eigen::Vector3d on_axis =
          symmetry.offset_mm + s * Eigen::Vector3d::UnitZ();
      EXPECT_LT((symmetries[k] * on_axis - on_axis).norm(), 1e-9);
    }
  }
  EXPECT_EQ(SymmetryTransformations(info, 0.5).size(), 7u);  // ceil(2 pi)
  EXPECT_EQ(SymmetryTransformations(info, 0.8).size(), 4u);  // ceil(3.93)
}

// Combined as the toolkit: C_k * D_j for every discrete D_j (identity
// included) and every discretised continuous C_k.
TEST(SymmetryTransformationsTest, CombinesDiscreteAndContinuous) {
  ModelInfo info;
  const Pose flip(
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
      Eigen::Vector3d(0, 0, 50));
  info.symmetries_discrete = {flip};
  info.symmetries_continuous = {ContinuousSymmetry()};
  const double step = 0.8;  // ceil(pi / 0.8) = 4 rotations about z
  const std::vector<Pose> symmetries = SymmetryTransformations(info, step);
  ASSERT_EQ(symmetries.size(), 8u);
  EXPECT_TRUE(IsIdentity(symmetries[0]));
  for (int j = 0; j < 2; ++j) {
    const Pose discrete = j == 0 ? Pose() : flip;
    for (int k = 0; k < 4; ++k) {
      const Pose continuous(
          Eigen::AngleAxisd(k * M_PI / 2, Eigen::Vector3d::UnitZ())
              .toRotationMatrix(),
          Eigen::Vector3d::Zero());
      const Pose expected = continuous * discrete;
      const Pose& actual = symmetries[4 * j + k];
      EXPECT_TRUE(actual.rotation().isApprox(expected.rotation(), 1e-12));
      EXPECT_LT((actual.translation_mm() - expected.translation_mm()).norm(),
                1e-9);
    }
  }
}

TEST(SymmetryTransformationsTest, RejectsBadInput) {
  ModelInfo info;
  ContinuousSymmetry zero_axis;
  zero_axis.axis = Eigen::Vector3d::Zero();
  info.symmetries_continuous = {zero_axis};
  EXPECT_THROW(SymmetryTransformations(info), Error);
  EXPECT_THROW(SymmetryTransformations(ModelInfo(), 0.0), Error);
}

}  // namespace
}  // namespace posesynth

#include "posesynth/estimate/inlier_refinement.h"

#include <gtest/gtest.h>

#include "../energy/synthetic_frame_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/estimate/refinement_scheme_factory.h"
#include "posesynth/eval/pose_errors.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

SyntheticFrame LightlyOccludedFrame(uint64_t seed) {
  SyntheticFrameOptions options;
  options.obj_id = 6;
  options.occluder_obj_id = 1;
  options.occluder_offset_mm = Eigen::Vector3d(70, 30, -120);
  options.outlier_fraction = 0.3;
  options.seed = seed;
  return MakeSyntheticFrame(options);
}

TEST(InlierRefinementTest, ReducesTheAddErrorFromFiveDegreesTenMillimetres) {
  const SyntheticFrame frame = LightlyOccludedFrame(11);
  ASSERT_LT(frame.visible_fraction(), 0.98);
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  InlierRefinement refinement((RefinementConfig()));
  const Observation observation = frame.observation();
  const PoseErrors errors(frame.model);
  Rng rng(2);
  for (int k = 0; k < 3; ++k) {
    const Pose start = testing::PerturbedPose(frame.truth, 5.0, 10.0, &rng);
    const ScoredPose hypothesis{start, energy.Evaluate(observation, start)};
    const ScoredPose refined =
        refinement.RefineOne(observation, energy, hypothesis);
    const double add_before = errors.AddMm(start, frame.truth);
    const double add_after = errors.AddMm(refined.pose, frame.truth);
    EXPECT_LT(add_after, 0.5 * add_before) << "start " << k;
    EXPECT_LT(add_after, 0.1 * frame.model.info.diameter_mm) << "start " << k;
    EXPECT_LT(refined.energy, hypothesis.energy);
    EXPECT_DOUBLE_EQ(refined.energy,
                     energy.Evaluate(observation, refined.pose));
  }
}

TEST(InlierRefinementTest, FindsInliersOnlyNearTheirCameraPoint) {
  const SyntheticFrame frame = LightlyOccludedFrame(12);
  InlierRefinement refinement((RefinementConfig()));
  std::vector<Eigen::Vector3d> object_points, camera_points;
  refinement.FindInliers(frame.observation(), frame.truth, &object_points,
                         &camera_points);
  // About 70% of the visible pixels carry correct coordinates.
  const int visible = cv::countNonZero(frame.visible_mask);
  EXPECT_GT(static_cast<int>(object_points.size()), visible / 3);
  for (size_t i = 0; i < object_points.size(); ++i) {
    EXPECT_LT((frame.truth * object_points[i] - camera_points[i]).norm(), 20.0);
  }
  // A pose 300 mm away has none: refinement keeps the hypothesis.
  const Pose far(frame.truth.rotation(),
                 frame.truth.translation_mm() + Eigen::Vector3d(300, 0, 0));
  refinement.FindInliers(frame.observation(), far, &object_points,
                         &camera_points);
  EXPECT_TRUE(object_points.empty());
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  const ScoredPose hypothesis{far, 1.0};
  const ScoredPose refined =
      refinement.RefineOne(frame.observation(), energy, hypothesis);
  EXPECT_EQ(refined.energy, 1.0);
  EXPECT_EQ(energy.cost().evaluations, 0);
}

TEST(RefinementSchemesTest, FactoryKnowsNoneAndInlier) {
  const std::vector<std::string> names = RefinementSchemeNames();
  ASSERT_GE(names.size(), 2u);
  EXPECT_EQ(names[0], "none");
  EXPECT_EQ(names[1], "inlier");
  for (const std::string& name : names) {
    EXPECT_EQ(MakeRefinementScheme(name, RefinementConfig())->name(), name);
  }
  try {
    MakeRefinementScheme("bogus", RefinementConfig());
    FAIL() << "no error for an unknown scheme";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("inlier"), std::string::npos);
  }
  RefinementConfig bad;
  bad.inlier_min_inliers = 2;
  EXPECT_THROW(MakeRefinementScheme("inlier", bad), Error);
}

TEST(RefinementSchemesTest, NoneReturnsTheLowestEnergyHypothesis) {
  const std::vector<ScoredPose> hypotheses = {
      {Pose(), 0.7},
      {Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3)), 0.2},
      {Pose(), 0.9}};
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  Rng rng(1);
  const ScoredPose best = MakeRefinementScheme("none", RefinementConfig())
                              ->Refine(Observation(), energy, hypotheses, rng);
  EXPECT_EQ(best.energy, 0.2);
  EXPECT_EQ(best.pose.translation_mm(), Eigen::Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace posesynth

// The design's exact combination: the learned energy (a tiny CnnEnergy)
// wrapped as the numeric-differentiation cost of CeresRefinement, alone and
// after the inlier stage (the "inlier+ceres" scheme), on a synthetic frame.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../energy/synthetic_frame_testing.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/se3.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/refinement_scheme_factory.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

// Parameter: the input's supersampling (CnnInputEncoding), 1 the paper's.
class CnnEnergyRefinementTest : public ::testing::TestWithParam<int> {
 protected:
  static void SetUpTestSuite() { ConfigureAllocatorForTorch(2); }

  CnnEnergyRefinementTest() : frame_(MakeSyntheticFrame(Options())) {
    CnnArchitecture architecture;
    architecture.input_size_px = 40;
    architecture.conv1 = architecture.conv2 = architecture.conv3 = 3;
    architecture.conv4 = architecture.fc1 = architecture.fc2 = 4;
    Rng rng(7);
    auto network = std::make_shared<EnergyNetwork>(architecture, rng);
    CnnInputEncoding encoding;
    encoding.depth_clip_diameters = 1.0;
    encoding.supersampling = GetParam();
    network->SetInputEncoding(encoding);
    CnnEnergyConfig config;
    config.max_triangles = 2000;
    energy_ = std::make_unique<CnnEnergy>(network, config);
  }
  static SyntheticFrameOptions Options() {
    SyntheticFrameOptions options;
    options.obj_id = 8;
    options.seed = 3;
    return options;
  }
  // The truth moved by 4 degrees and 8 mm.
  Pose Start() const {
    return Pose(
        SO3Exp(Eigen::Vector3d(0.0, 0.07, 0.0)) * frame_.truth.rotation(),
        frame_.truth.translation_mm() + Eigen::Vector3d(8, 0, 0));
  }

  SyntheticFrame frame_;
  std::unique_ptr<CnnEnergy> energy_;
};

TEST_P(CnnEnergyRefinementTest, CeresNeverRaisesTheLearnedEnergy) {
  const Observation observation = frame_.observation();
  const Pose start = Start();
  const ScoredPose scored{start, energy_->Evaluate(observation, start)};
  CeresRefinementOptions options;
  options.max_energy_evaluations = 60;
  energy_->ResetCost();
  const CeresRefinementResult result =
      CeresRefinement(options).Refine(observation, *energy_, scored);
  EXPECT_LE(result.pose.energy, scored.energy);
  EXPECT_LE(result.energy_evaluations, 60);
  EXPECT_EQ(result.energy_evaluations, energy_->cost().evaluations);
  EXPECT_TRUE(result.pose.pose.translation_mm().allFinite());
  // The reported energy is the network's at the returned pose.
  EXPECT_NEAR(energy_->Evaluate(observation, result.pose.pose),
              result.pose.energy, 1e-4 * (1.0 + std::abs(result.pose.energy)));
  if (result.improved) {
    EXPECT_LT(result.pose.energy, scored.energy);
  }
}

TEST_P(CnnEnergyRefinementTest, InlierThenCeresKeepsTheBestItSaw) {
  const Observation observation = frame_.observation();
  RefinementConfig config;
  config.inlier_num_refined = 2;
  config.ceres.max_energy_evaluations = 40;
  const std::unique_ptr<RefinementScheme> scheme =
      MakeRefinementScheme("inlier+ceres", config);
  std::vector<ScoredPose> hypotheses;
  for (const Pose& pose : {Start(), frame_.truth}) {
    hypotheses.push_back({pose, energy_->Evaluate(observation, pose)});
  }
  std::sort(hypotheses.begin(), hypotheses.end(),
            [](const ScoredPose& a, const ScoredPose& b) {
              return a.energy < b.energy;
            });
  Rng rng(2);
  const ScoredPose result =
      scheme->Refine(observation, *energy_, hypotheses, rng);
  EXPECT_LE(result.energy, hypotheses.front().energy);
  EXPECT_NEAR(energy_->Evaluate(observation, result.pose), result.energy,
              1e-4 * (1.0 + std::abs(result.energy)));
}

INSTANTIATE_TEST_SUITE_P(Supersampling, CnnEnergyRefinementTest,
                         ::testing::Values(1, 3));

}  // namespace
}  // namespace posesynth

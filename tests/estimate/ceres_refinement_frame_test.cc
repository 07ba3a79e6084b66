#include <gtest/gtest.h>

#include <cmath>

#include "../energy/synthetic_frame_testing.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/eval/pose_errors.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

// On a rendered frame (LM-O model, a partial occluder, noisy depth, 30%
// outlier coordinates), the Ceres stage with Brachmann's energy descends from
// starts 5 deg and 10 mm off the true pose: lower energy and lower ADD, a
// unit quaternion throughout, within the evaluation budget.
TEST(CeresRefinementFrameTest, LowersEnergyAndAddFromFiveDegreesTenMm) {
  SyntheticFrameOptions frame_options;
  frame_options.obj_id = 6;
  frame_options.occluder_obj_id = 1;
  frame_options.occluder_offset_mm = Eigen::Vector3d(70, 30, -120);
  frame_options.outlier_fraction = 0.3;
  frame_options.seed = 21;
  const SyntheticFrame frame = MakeSyntheticFrame(frame_options);
  const Observation observation = frame.observation();
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  CeresRefinementOptions options;
  options.max_iterations = 10;
  options.max_energy_evaluations = 150;
  const CeresRefinement refinement(options);
  const PoseErrors errors(frame.model);
  Rng rng(5);
  double add_before_sum = 0.0, add_after_sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const Pose start = testing::PerturbedPose(frame.truth, 5.0, 10.0, &rng);
    const ScoredPose scored{start, energy.Evaluate(observation, start)};
    energy.ResetCost();
    const CeresRefinementResult result =
        refinement.Refine(observation, energy, scored);
    const double add_before = errors.AddMm(start, frame.truth);
    const double add_after = errors.AddMm(result.pose.pose, frame.truth);
    EXPECT_TRUE(result.improved)
        << "start " << k << ": " << result.solver_report;
    EXPECT_LT(result.pose.energy, scored.energy) << "start " << k;
    EXPECT_LT(add_after, add_before) << "start " << k;
    EXPECT_DOUBLE_EQ(result.pose.energy,
                     energy.Evaluate(observation, result.pose.pose));
    EXPECT_LT(result.max_quaternion_norm_error, 1e-9);
    EXPECT_LE(result.energy_evaluations, options.max_energy_evaluations);
    add_before_sum += add_before;
    add_after_sum += add_after;
    std::printf("start %d: E %.4f -> %.4f, ADD %.2f -> %.2f mm, %d evals, %s\n",
                k, scored.energy, result.pose.energy, add_before, add_after,
                result.energy_evaluations, result.solver_report.c_str());
  }
  EXPECT_LT(add_after_sum, 0.8 * add_before_sum);
}

}  // namespace
}  // namespace posesynth

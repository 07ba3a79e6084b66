#include "posesynth/estimate/pose_estimator.h"

#include <gtest/gtest.h>

#include "../energy/synthetic_frame_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/eval/pose_errors.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

// A lightly occluded object (the driller partly behind the ape) with exact
// predictions of which 40% of the pixels carry outlier coordinates, and a
// probability that also fires on part of the occluder.
SyntheticFrame TinyScene() {
  SyntheticFrameOptions options;
  options.obj_id = 8;  // driller
  options.occluder_obj_id = 1;
  options.occluder_offset_mm = Eigen::Vector3d(60, 20, -150);
  options.outlier_fraction = 0.4;
  options.seed = 21;
  SyntheticFrame frame = MakeSyntheticFrame(options);
  frame.prediction.probability.setTo(0.3f, frame.depth_mm < 600.0f);
  return frame;
}

PoseEstimatorConfig SmallConfig(const std::string& scheme) {
  PoseEstimatorConfig config;
  config.hypotheses.num_hypotheses = 60;
  config.refinement_scheme = scheme;
  config.refinement.inlier_num_refined = 5;
  return config;
}

TEST(PoseEstimatorTest, FindsTheLightlyOccludedObject) {
  const SyntheticFrame frame = TinyScene();
  ASSERT_GT(frame.visible_fraction(), 0.5);
  ASSERT_LT(frame.visible_fraction(), 0.97);
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  PoseEstimator estimator(SmallConfig("inlier"), energy);
  Rng rng(5);
  const EstimateResult result = estimator.Estimate(frame.observation(), rng);
  EXPECT_LT(PoseErrors(frame.model).AddMm(result.estimate.pose, frame.truth),
            0.1 * frame.model.info.diameter_mm);
  EXPECT_EQ(result.stats.num_hypotheses, 60);
  EXPECT_GT(result.stats.energy_evaluations, 60);
  EXPECT_EQ(result.stats.energy_evaluations, energy.cost().evaluations);
  EXPECT_GE(result.stats.hypothesis_attempts, 60);
  EXPECT_GT(result.stats.scoring_s, 0.0);
}

TEST(PoseEstimatorTest, StagesComposeAndRepeatWithTheSeed) {
  const SyntheticFrame frame = TinyScene();
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  PoseEstimator estimator(SmallConfig("inlier"), energy);
  Rng rng(9);
  EstimateStats stats;
  const std::vector<ScoredPose> scored =
      estimator.ScoredHypotheses(frame.observation(), rng, &stats);
  ASSERT_EQ(scored.size(), 60u);
  for (size_t i = 1; i < scored.size(); ++i) {
    EXPECT_LE(scored[i - 1].energy, scored[i].energy);
  }
  EXPECT_EQ(stats.energy_evaluations, 60);
  // Refining the same hypotheses: "none" gives the first, "inlier" no worse.
  const std::unique_ptr<RefinementScheme> none =
      MakeRefinementScheme("none", RefinementConfig());
  const ScoredPose best =
      estimator.Refine(frame.observation(), scored, *none, rng, &stats);
  EXPECT_EQ(best.energy, scored.front().energy);
  const ScoredPose refined =
      estimator.Refine(frame.observation(), scored, rng, &stats);
  EXPECT_LE(refined.energy, best.energy);

  // The same seed gives the same estimate.
  Rng rng_a(33), rng_b(33);
  const EstimateResult a = estimator.Estimate(frame.observation(), rng_a);
  const EstimateResult b = estimator.Estimate(frame.observation(), rng_b);
  EXPECT_EQ(a.estimate.energy, b.estimate.energy);
  EXPECT_TRUE(a.estimate.pose.rotation() == b.estimate.pose.rotation());
}

// An energy that knows the truth: sign x ADD(H, H_gt) in mm.
class AddToTruthEnergy : public Energy {
 public:
  AddToTruthEnergy(const SyntheticFrame& frame, double sign)
      : errors_(frame.model), truth_(frame.truth), sign_(sign) {}
  double Evaluate(const Observation& /*observation*/,
                  const Pose& pose) override {
    ++cost_.evaluations;
    return sign_ * errors_.AddMm(pose, truth_);
  }

 private:
  PoseErrors errors_;
  Pose truth_;
  double sign_;
};

TEST(PoseEstimatorTest, WithASearchEnergyTheEnergyChoosesAmongTheRefined) {
  const SyntheticFrame frame = TinyScene();
  const PoseErrors errors(frame.model);
  BrachmannEnergy search((BrachmannEnergyConfig()));
  PoseEstimator alone(SmallConfig("inlier"), search);
  Rng rng_alone(17);
  const Pose searched =
      alone.Estimate(frame.observation(), rng_alone).estimate.pose;
  const double searched_add_mm = errors.AddMm(searched, frame.truth);

  // The same search (same seed), decided by the truth: an estimate at
  // least as close as the search energy's own choice, which is among the
  // candidates; decided by its opposite, one at least as far.
  AddToTruthEnergy closest(frame, 1.0), farthest(frame, -1.0);
  PoseEstimator by_truth(SmallConfig("inlier"), closest, &search);
  Rng rng_truth(17);
  search.ResetCost();
  const EstimateResult best = by_truth.Estimate(frame.observation(), rng_truth);
  EXPECT_LE(errors.AddMm(best.estimate.pose, frame.truth), searched_add_mm);
  EXPECT_DOUBLE_EQ(best.estimate.energy,
                   errors.AddMm(best.estimate.pose, frame.truth));
  // The deciding energy scores only the 5 refined candidates.
  EXPECT_EQ(best.stats.energy_evaluations, 5);
  EXPECT_EQ(closest.cost().evaluations, 5);
  EXPECT_EQ(best.stats.search_evaluations, search.cost().evaluations);
  EXPECT_GT(best.stats.search_evaluations, 60);

  PoseEstimator by_opposite(SmallConfig("inlier"), farthest, &search);
  Rng rng_opposite(17);
  const Pose worst =
      by_opposite.Estimate(frame.observation(), rng_opposite).estimate.pose;
  EXPECT_GE(errors.AddMm(worst, frame.truth), searched_add_mm);
  EXPECT_GT(errors.AddMm(worst, frame.truth),
            errors.AddMm(best.estimate.pose, frame.truth));
}

TEST(PoseEstimatorTest, NoUsablePredictionIsAnError) {
  SyntheticFrame frame = TinyScene();
  frame.prediction.probability.setTo(0.0f);
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  PoseEstimator estimator(SmallConfig("none"), energy);
  Rng rng(1);
  EXPECT_TRUE(estimator.ScoredHypotheses(frame.observation(), rng).empty());
  EXPECT_THROW(estimator.Estimate(frame.observation(), rng), Error);
  EXPECT_THROW(PoseEstimator(SmallConfig("bogus"), energy), Error);
}

}  // namespace
}  // namespace posesynth

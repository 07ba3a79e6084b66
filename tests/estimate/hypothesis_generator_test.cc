#include "posesynth/estimate/hypothesis_generator.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "../energy/synthetic_frame_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/estimate/hypothesis_ransac.h"
#include "posesynth/estimate/rigid_transform_estimator.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

bool Near(const Pose& pose, const Pose& truth, double max_angle_deg,
          double max_translation_mm) {
  return RotationAngleBetween(pose.rotation(), truth.rotation()) * 180.0 /
                 M_PI <
             max_angle_deg &&
         (pose.translation_mm() - truth.translation_mm()).norm() <
             max_translation_mm;
}

int CountNear(const std::vector<Pose>& poses, const Pose& truth) {
  return static_cast<int>(std::count_if(
      poses.begin(), poses.end(),
      [&](const Pose& pose) { return Near(pose, truth, 5.0, 10.0); }));
}

TEST(HypothesisGeneratorTest, ExactPredictionsRecoverTheTruePose) {
  SyntheticFrameOptions options;
  options.obj_id = 6;
  const SyntheticFrame frame = MakeSyntheticFrame(options);
  Rng rng(3);
  const Hypotheses hypotheses =
      GenerateHypotheses(frame.observation(), HypothesisConfig(), rng);
  ASSERT_EQ(hypotheses.poses.size(), 210u);
  // Every triplet is correct up to 1.5 mm depth noise: most hypotheses lie
  // near the truth (triplets of close pixels amplify the noise), and the
  // energy picks one of them.
  EXPECT_GT(CountNear(hypotheses.poses, frame.truth), 105);
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  const std::vector<double> energies =
      energy.EvaluateBatch(frame.observation(), hypotheses.poses);
  const size_t best =
      std::min_element(energies.begin(), energies.end()) - energies.begin();
  EXPECT_TRUE(Near(hypotheses.poses[best], frame.truth, 3.0, 5.0));
}

TEST(HypothesisGeneratorTest, HalfOutliersStillRecoverTheTruePose) {
  SyntheticFrameOptions options;
  options.obj_id = 6;
  options.outlier_fraction = 0.5;
  const SyntheticFrame frame = MakeSyntheticFrame(options);
  Rng rng(4);
  const Hypotheses hypotheses =
      GenerateHypotheses(frame.observation(), HypothesisConfig(), rng);
  ASSERT_EQ(hypotheses.poses.size(), 210u);
  // A triplet is all inliers with probability 1/8; the 5% check rejects most
  // of the others, so a good share of the kept hypotheses is right.
  EXPECT_GT(CountNear(hypotheses.poses, frame.truth), 30);
  // The energy picks one of them.
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  const std::vector<double> energies =
      energy.EvaluateBatch(frame.observation(), hypotheses.poses);
  const size_t best =
      std::min_element(energies.begin(), energies.end()) - energies.begin();
  EXPECT_TRUE(Near(hypotheses.poses[best], frame.truth, 5.0, 10.0));
}

TEST(HypothesisGeneratorTest, NoUsablePixelGivesNoHypothesis) {
  SyntheticFrameOptions options;
  SyntheticFrame frame = MakeSyntheticFrame(options);
  frame.prediction.probability.setTo(0.0f);
  Rng rng(5);
  const Hypotheses hypotheses =
      GenerateHypotheses(frame.observation(), HypothesisConfig(), rng);
  EXPECT_TRUE(hypotheses.poses.empty());
}

TEST(HypothesisGeneratorTest, RejectsBadConfig) {
  SyntheticFrame frame = MakeSyntheticFrame(SyntheticFrameOptions());
  Rng rng(5);
  HypothesisConfig config;
  config.max_attempts = 10;  // fewer than num_hypotheses
  EXPECT_THROW(GenerateHypotheses(frame.observation(), config, rng), Error);
  EXPECT_THROW(GenerateHypotheses(Observation(), HypothesisConfig(), rng),
               Error);
}

// The generic loop with a sampler of exact correspondences of a known
// transform, every other draw failing, and every third one corrupted.
class ToySampler {
 public:
  explicit ToySampler(const Pose& pose) : pose_(pose) {}
  bool Sample(Rng& rng, std::vector<Eigen::Vector3d>* x,
              std::vector<Eigen::Vector3d>* y) {
    ++draws_;
    if (draws_ % 2 == 0) return false;
    for (int i = 0; i < RigidTransformEstimator::kMinNumSamples; ++i) {
      const Eigen::Vector3d point(rng.Uniform(-50, 50), rng.Uniform(-50, 50),
                                  rng.Uniform(-50, 50));
      x->push_back(point);
      y->push_back(pose_ * point);
    }
    if (draws_ % 3 == 0) (*y)[0] += Eigen::Vector3d(30, 0, 0);
    return true;
  }

 private:
  Pose pose_;
  int draws_ = 0;
};

TEST(HypothesisRansacTest, KeepsModelsFittingTheirSampleWithinTheBound) {
  const Pose truth(SO3Exp(Eigen::Vector3d(0.1, 0.2, -0.3)),
                   Eigen::Vector3d(1, 2, 500));
  ToySampler sampler(truth);
  Rng rng(1);
  HypothesisRansacOptions options;
  options.num_hypotheses = 10;
  options.max_attempts = 1000;
  options.max_residual = 1.0;
  const auto report =
      HypothesisRansac<RigidTransformEstimator>(options, sampler, rng);
  ASSERT_EQ(report.models.size(), 10u);
  for (const Pose& pose : report.models) {
    EXPECT_TRUE(Near(pose, truth, 1e-3, 1e-3));
  }
  // Draws 1, 5, 7, 11, 13, ... (odd, not multiples of 3) succeed: the 10th
  // is draw 29.
  EXPECT_EQ(report.attempts, 29);

  options.max_attempts = 7;  // bounded: 3 kept in 7 attempts
  ToySampler bounded(truth);
  EXPECT_EQ(HypothesisRansac<RigidTransformEstimator>(options, bounded, rng)
                .models.size(),
            3u);
}

}  // namespace
}  // namespace posesynth

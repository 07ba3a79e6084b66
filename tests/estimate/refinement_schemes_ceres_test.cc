#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <vector>

#include "posesynth/core/error.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"
#include "posesynth/core/se3.h"
#include "posesynth/estimate/annealing_scheme.h"
#include "posesynth/estimate/ceres_scheme.h"

namespace posesynth {
namespace {

constexpr double kPi = 3.14159265358979323846;

// E(H) = mean_k |H x_k - H* x_k|^2 over points on a sphere of radius 50 mm.
class ToyEnergy : public Energy {
 public:
  explicit ToyEnergy(const Pose& truth) : truth_(truth) {
    Rng rng(4);
    for (int i = 0; i < 32; ++i) {
      points_.push_back(
          50.0 * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian())
                     .normalized());
    }
  }
  double Evaluate(const Observation&, const Pose& pose) override {
    ++cost_.evaluations;
    double sum = 0.0;
    for (const Eigen::Vector3d& x : points_)
      sum += (pose * x - truth_ * x).squaredNorm();
    return sum / points_.size();
  }

 private:
  Pose truth_;
  std::vector<Eigen::Vector3d> points_;
};

// A scheme that returns a fixed pose: the first stage of a chain under test.
class FixedScheme : public RefinementScheme {
 public:
  explicit FixedScheme(ScoredPose pose) : pose_(pose) {}
  std::string name() const override { return "fixed"; }
  ScoredPose Refine(const Observation&, Energy&, const std::vector<ScoredPose>&,
                    Rng&) override {
    return pose_;
  }

 private:
  ScoredPose pose_;
};

// Records the hypotheses it was given and returns the first.
class RecordingScheme : public RefinementScheme {
 public:
  std::string name() const override { return "recording"; }
  ScoredPose Refine(const Observation&, Energy&,
                    const std::vector<ScoredPose>& hypotheses, Rng&) override {
    seen = hypotheses;
    return hypotheses.front();
  }
  std::vector<ScoredPose> seen;
};

class SchemesTest : public ::testing::Test {
 protected:
  SchemesTest()
      : camera_(572.4, 573.6, 325.3, 242.0, 640, 480),
        rng_(17),
        truth_(RandomRotation(rng_), Eigen::Vector3d(-20.0, 35.0, 900.0)),
        energy_(truth_) {
    model_.info.diameter_mm = 100.0;
    observation_.camera = &camera_;
    observation_.model = &model_;
  }

  Pose Off(double angle_deg, double offset_mm) {
    const Eigen::Vector3d axis(rng_.Gaussian(), rng_.Gaussian(),
                               rng_.Gaussian());
    const Eigen::Vector3d direction(rng_.Gaussian(), rng_.Gaussian(),
                                    rng_.Gaussian());
    return Pose(
        SO3Exp(axis.normalized() * angle_deg * kPi / 180.0) * truth_.rotation(),
        truth_.translation_mm() + offset_mm * direction.normalized());
  }
  std::vector<ScoredPose> Sorted(const std::vector<Pose>& poses) {
    std::vector<ScoredPose> scored;
    for (const Pose& p : poses)
      scored.push_back({p, energy_.Evaluate(observation_, p)});
    std::sort(scored.begin(), scored.end(),
              [](const ScoredPose& a, const ScoredPose& b) {
                return a.energy < b.energy;
              });
    return scored;
  }
  double ErrorMm(const Pose& pose) {
    return std::sqrt(energy_.Evaluate(observation_, pose));
  }

  Camera camera_;
  Rng rng_;
  Pose truth_;
  ToyEnergy energy_;
  ObjectModel model_;
  Observation observation_;
};

TEST_F(SchemesTest, CeresSchemeDescendsFromTheBestHypotheses) {
  const std::vector<ScoredPose> hypotheses =
      Sorted({Off(6.0, 10.0), Off(20.0, 40.0), Off(60.0, 100.0)});
  CeresRefinementOptions options;
  options.max_iterations = 30;
  options.max_energy_evaluations = 600;
  CeresScheme scheme(options, 2);
  Rng rng(1);
  const ScoredPose result =
      scheme.Refine(observation_, energy_, hypotheses, rng);
  EXPECT_LT(result.energy, hypotheses.front().energy);
  EXPECT_LT(ErrorMm(result.pose), 0.5);
  EXPECT_THROW(CeresScheme(options, 0), Error);
  EXPECT_THROW(scheme.Refine(observation_, energy_, {}, rng), Error);
}

TEST_F(SchemesTest, ChainGivesTheSecondSchemeTheFirstsEstimateFirst) {
  const std::vector<ScoredPose> hypotheses =
      Sorted({Off(20.0, 40.0), Off(30.0, 60.0)});
  const ScoredPose better = {truth_, -1.0};
  auto recording = std::make_unique<RecordingScheme>();
  RecordingScheme* second = recording.get();
  ChainedScheme chain(std::make_unique<FixedScheme>(better),
                      std::move(recording));
  EXPECT_EQ(chain.name(), "fixed+recording");
  Rng rng(1);
  const ScoredPose result =
      chain.Refine(observation_, energy_, hypotheses, rng);
  EXPECT_EQ(result.energy, -1.0);
  ASSERT_EQ(second->seen.size(), 3u);
  for (size_t i = 1; i < second->seen.size(); ++i)
    EXPECT_LE(second->seen[i - 1].energy, second->seen[i].energy);
}

TEST_F(SchemesTest, DistinctStartsSkipNearDuplicates) {
  AnnealingOptions options;
  options.num_chains = 3;
  const AnnealingScheme scheme(options, CeresRefinementOptions());
  const Pose a = Off(40.0, 80.0);
  const Pose a_near(a.rotation(),
                    a.translation_mm() + Eigen::Vector3d(3, 0, 0));
  const Pose b = Off(90.0, 150.0);
  const std::vector<ScoredPose> hypotheses = {
      {a, 1.0}, {a_near, 2.0}, {b, 3.0}, {truth_, 4.0}};
  EXPECT_EQ(scheme.DistinctStarts(hypotheses, 100.0),
            (std::vector<int>{0, 2, 3}));
}

// Near-duplicate best hypotheses far from the truth: the chains (from
// distinct starts) and the Ceres polish reach the minimum of the smooth
// energy, within the evaluation bound.
TEST_F(SchemesTest, AnnealingLowersTheEnergyBelowEveryStart) {
  std::vector<Pose> poses;
  const Pose wrong = Off(35.0, 60.0);
  for (int i = 0; i < 5; ++i)
    poses.emplace_back(wrong.rotation(),
                       wrong.translation_mm() + Eigen::Vector3d(i, 0, 0));
  for (int i = 0; i < 20; ++i) poses.push_back(Off(90.0, 300.0));
  const std::vector<ScoredPose> hypotheses = Sorted(poses);

  AnnealingOptions options;
  options.num_chains = 4;
  options.steps = 60;
  CeresRefinementOptions ceres;
  ceres.max_iterations = 30;
  ceres.max_energy_evaluations = 600;
  AnnealingScheme scheme(options, ceres);
  Rng rng(3);
  energy_.ResetCost();
  const ScoredPose result =
      scheme.Refine(observation_, energy_, hypotheses, rng);
  EXPECT_LT(result.energy, hypotheses.front().energy);
  EXPECT_LT(ErrorMm(result.pose), 1.0);
  // Chains x steps Metropolis proposals plus at most one Ceres budget.
  EXPECT_LE(energy_.cost().evaluations - 1, 4 * 60 + 600);
}

TEST(AnnealingOptionsTest, RejectsBadOptions) {
  AnnealingOptions options;
  options.steps = 0;
  EXPECT_THROW(options.Validate(), Error);
  options = AnnealingOptions();
  options.final_temperature = 0.0;
  EXPECT_THROW(options.Validate(), Error);
  options = AnnealingOptions();
  options.initial_sigmas.rotation_rad = -1.0;
  EXPECT_THROW(options.Validate(), Error);
}

}  // namespace
}  // namespace posesynth

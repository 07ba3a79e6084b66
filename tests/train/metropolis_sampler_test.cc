#include "posesynth/train/metropolis_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"

namespace posesynth {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// A posterior known in closed form on SO(3) x R^3. With the coordinates
//   omega = log(R R0^T),  tau = T - T0,
// the Haar measure is  J(|omega|) d omega,  J(theta) = 2 (1 - cos theta) /
// theta^2  (the Jacobian of the exponential map), so the energy
//   E(R, T) = 1/2 z^T A z + ln J(|omega|),   z = (omega, tau),
// has density exp(-E) J = exp(-1/2 z^T A z) in z: z ~ N(0, A^-1) exactly
// (truncated to |omega| < pi, which at the spreads below has probability
// below 1e-5). Without the ln J term the rotation part is not Gaussian.
class GaussianOnSe3 {
 public:
  GaussianOnSe3(const Pose& mode, const Matrix6& covariance,
                bool with_haar_jacobian)
      : mode_(mode),
        precision_(covariance.inverse()),
        with_haar_jacobian_(with_haar_jacobian) {}

  Vector6 Coordinates(const Pose& pose) const {
    Vector6 z;
    z.head<3>() = SO3Log(pose.rotation() * mode_.rotation().transpose());
    z.tail<3>() = pose.translation_mm() - mode_.translation_mm();
    return z;
  }

  double Energy(const Pose& pose) const {
    const Vector6 z = Coordinates(pose);
    const double theta = z.head<3>().norm();
    const double jacobian =
        theta < 1e-4 ? 1.0 - theta * theta / 12.0
                     : 2.0 * (1.0 - std::cos(theta)) / (theta * theta);
    return 0.5 * z.dot(precision_ * z) +
           (with_haar_jacobian_ ? std::log(jacobian) : 0.0);
  }

 private:
  Pose mode_;
  Matrix6 precision_;
  bool with_haar_jacobian_;
};

Matrix6 TargetCovariance() {
  Matrix6 c = Matrix6::Zero();
  // Rotation (rad^2): spreads of 0.5-0.6 rad, where the manifold matters,
  // with a correlation between the first two axes.
  c.block<3, 3>(0, 0) << 0.36, 0.10, 0.0, 0.10, 0.20, 0.0, 0.0, 0.0, 0.25;
  // Translation (mm^2).
  c.block<3, 3>(3, 3) << 25.0, 10.0, 0.0, 10.0, 16.0, 0.0, 0.0, 0.0, 9.0;
  return c;
}

struct ChainMoments {
  Vector6 mean;
  Matrix6 covariance;
  Vector6 mean_error;        // batch-means standard error of the mean
  Matrix6 covariance_error;  // batch-means standard error of (z z^T)
  double acceptance_rate;
};

// Sigmas near the target's spreads.
constexpr ProposalSigmas kFittingSigmas = {0.35, 4.0};

ChainMoments SampleMoments(const GaussianOnSe3& target, const Pose& mode,
                           const ProposalSigmas& sigmas = kFittingSigmas,
                           double target_acceptance = 0.0) {
  // One long chain; its correlated samples are summarised by batch means
  // (Flegal & Jones 2010): the batch averages are nearly independent when a
  // batch is much longer than the autocorrelation time (tens of steps here).
  constexpr int kBatches = 100;
  constexpr int kBatchSteps = 3000;
  MetropolisConfig config;
  config.sigmas = sigmas;
  config.num_steps = kBatches * kBatchSteps + 1000;
  config.burn_in = 1000;
  config.target_acceptance = target_acceptance;
  const MetropolisSampler sampler(config);
  Rng rng(2015);
  const MetropolisChain chain = sampler.Run(
      [&](const Pose& pose) { return target.Energy(pose); }, mode, rng);
  EXPECT_EQ(chain.samples.size(), size_t{kBatches * kBatchSteps});

  std::vector<Vector6> batch_mean(kBatches, Vector6::Zero());
  std::vector<Matrix6> batch_second(kBatches, Matrix6::Zero());
  for (int b = 0; b < kBatches; ++b) {
    for (int i = 0; i < kBatchSteps; ++i) {
      const Vector6 z = target.Coordinates(chain.samples[b * kBatchSteps + i]);
      batch_mean[b] += z / kBatchSteps;
      batch_second[b] += z * z.transpose() / kBatchSteps;
    }
  }
  ChainMoments m;
  m.mean.setZero();
  Matrix6 second = Matrix6::Zero();
  for (int b = 0; b < kBatches; ++b) {
    m.mean += batch_mean[b] / kBatches;
    second += batch_second[b] / kBatches;
  }
  m.covariance = second - m.mean * m.mean.transpose();
  Vector6 mean_var = Vector6::Zero();
  Matrix6 second_var = Matrix6::Zero();
  for (int b = 0; b < kBatches; ++b) {
    mean_var += (batch_mean[b] - m.mean).cwiseAbs2() / (kBatches - 1);
    second_var += (batch_second[b] - second).cwiseAbs2() / (kBatches - 1);
  }
  m.mean_error = (mean_var / kBatches).cwiseSqrt();
  m.covariance_error = (second_var / kBatches).cwiseSqrt();
  m.acceptance_rate = chain.kept_acceptance_rate();
  return m;
}

// The moments of the chain match those of the closed-form posterior.
void ExpectPosteriorMoments(const ChainMoments& m, const Matrix6& truth) {
  for (int i = 0; i < 6; ++i) {
    const double sigma = std::sqrt(truth(i, i));
    // The test has power: the standard errors are a few % of the spread.
    ASSERT_LT(m.mean_error[i], 0.05 * sigma) << i;
    // 4.5 standard errors: a false alarm in 1 of ~10^5 per entry.
    EXPECT_NEAR(m.mean[i], 0.0, 4.5 * m.mean_error[i]) << i;
    for (int j = 0; j < 6; ++j) {
      const double scale = std::sqrt(truth(i, i) * truth(j, j));
      ASSERT_LT(m.covariance_error(i, j), 0.05 * scale) << i << "," << j;
      EXPECT_NEAR(m.covariance(i, j), truth(i, j),
                  4.5 * m.covariance_error(i, j) + 1e-3 * scale)
          << i << "," << j;
    }
  }
}

TEST(MetropolisSamplerTest, SamplesMatchClosedFormPosteriorOnSe3) {
  const Pose mode(SO3Exp(Eigen::Vector3d(0.3, -1.2, 0.7)),
                  Eigen::Vector3d(40, -20, 800));
  const Matrix6 truth = TargetCovariance();
  const ChainMoments m = SampleMoments(GaussianOnSe3(mode, truth, true), mode);
  EXPECT_GT(m.acceptance_rate, 0.1);
  EXPECT_LT(m.acceptance_rate, 0.7);
  ExpectPosteriorMoments(m, truth);
}

TEST(MetropolisSamplerTest,
     AdaptedScaleReachesTargetAcceptanceOnSamePosterior) {
  // Sigmas 10x too wide: without adaptation almost every proposal lands far
  // out in the tails. Adapted during burn-in toward 0.3, the kept chain
  // accepts near 0.3 and, its kernel fixed after burn-in, still samples the
  // posterior exactly.
  const Pose mode(SO3Exp(Eigen::Vector3d(-0.4, 0.2, 1.1)),
                  Eigen::Vector3d(-30, 10, 600));
  const Matrix6 truth = TargetCovariance();
  const ProposalSigmas wide = {3.5, 40.0};
  const GaussianOnSe3 target(mode, truth, true);
  const ChainMoments fixed = SampleMoments(target, mode, wide);
  EXPECT_LT(fixed.acceptance_rate, 0.05);
  const ChainMoments adapted = SampleMoments(target, mode, wide, 0.3);
  EXPECT_GT(adapted.acceptance_rate, 0.2);
  EXPECT_LT(adapted.acceptance_rate, 0.4);
  ExpectPosteriorMoments(adapted, truth);
}

TEST(MetropolisSamplerTest, SameMomentsWouldBeRejectedWithoutHaarJacobian) {
  // Control: a sampler that ignored the manifold (treating exp(-1/2 z^T A z)
  // as the density in omega) gives rotation variances that the tolerances
  // above reject, i.e. the test can tell a manifold error.
  const Pose mode;
  const Matrix6 truth = TargetCovariance();
  const ChainMoments m = SampleMoments(GaussianOnSe3(mode, truth, false), mode);
  int outside = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(m.covariance(i, i) - truth(i, i)) >
        4.5 * m.covariance_error(i, i) + 1e-3 * truth(i, i)) {
      ++outside;
    }
  }
  EXPECT_GT(outside, 0);
}

TEST(MetropolisSamplerTest, KeepsStatesAfterBurnInAndCountsAcceptance) {
  MetropolisConfig config;
  config.sigmas = {0.1, 5.0};
  const MetropolisSampler sampler(config);  // 130 steps, 30 burn-in
  Rng rng(1);
  const Pose start(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 500));
  const MetropolisChain flat =
      sampler.Run([](const Pose&) { return 0.0; }, start, rng);
  EXPECT_EQ(flat.samples.size(), 100u);
  EXPECT_EQ(flat.proposed, 130);
  EXPECT_EQ(flat.accepted, 130);  // equal energy: always accepted
  EXPECT_EQ(flat.kept_accepted, 100);
  // Every proposal infinite: the chain stays at the start.
  int calls = 0;
  const MetropolisChain stuck = sampler.Run(
      [&](const Pose&) {
        return calls++ == 0 ? 0.0 : std::numeric_limits<double>::infinity();
      },
      start, rng);
  EXPECT_EQ(stuck.accepted, 0);
  EXPECT_EQ(stuck.acceptance_rate(), 0.0);
  for (const Pose& pose : stuck.samples) {
    EXPECT_EQ(pose.translation_mm(), start.translation_mm());
  }
  EXPECT_THROW(MetropolisSampler({{0.1, 1.0}, 30, 30}), Error);
  EXPECT_THROW(MetropolisSampler({{0.1, 1.0}, 130, 30, 1.0}), Error);
  EXPECT_THROW(MetropolisSampler({{0.1, 1.0}, 130, 30, -0.1}), Error);
}

TEST(MetropolisSamplerTest, AcceptsUphillMovesAtRateExpMinusDeltaE) {
  // Two states: energy 0 at the start, energy d everywhere else; from the
  // start every proposal is uphill by d and accepted with exp(-d).
  MetropolisConfig config;
  config.sigmas = {0.1, 5.0};
  config.num_steps = 1;
  config.burn_in = 0;
  const MetropolisSampler sampler(config);
  const double d = 1.3;
  Rng rng(2);
  const Pose start;
  int accepted = 0;
  const int trials = 20000;
  for (int i = 0; i < trials; ++i) {
    accepted += sampler
                    .Run(
                        [&](const Pose& p) {
                          return p.translation_mm().isZero() ? 0.0 : d;
                        },
                        start, rng)
                    .accepted;
  }
  const double p = std::exp(-d);
  // Binomial standard error sqrt(p (1-p) / n) ~ 0.0023; 5 of them.
  EXPECT_NEAR(static_cast<double>(accepted) / trials, p,
              5 * std::sqrt(p * (1 - p) / trials));
}

}  // namespace
}  // namespace posesynth

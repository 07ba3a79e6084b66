#include "posesynth/core/metropolis_proposal.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ks_test_util.h"
#include "posesynth/core/error.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/se3.h"

namespace posesynth {
namespace {

// |e| for e ~ N(0, s^2 I_3) is Maxwell distributed:
//   F(r) = erf(r / (s sqrt 2)) - sqrt(2/pi) (r/s) exp(-r^2 / (2 s^2)).
double MaxwellCdf(double r, double sigma) {
  const double x = r / sigma;
  return std::erf(x / std::sqrt(2.0)) -
         std::sqrt(2.0 / M_PI) * x * std::exp(-x * x / 2.0);
}

double NormalCdf(double x, double sigma) {
  return 0.5 * (1.0 + std::erf(x / (sigma * std::sqrt(2.0))));
}

constexpr int kDraws = 20000;

TEST(MetropolisProposalTest, RotationAngleFollowsEulerVectorNorm) {
  const double sigma_rad = 0.2;
  const MetropolisProposal proposal({sigma_rad, 5.0});
  Rng rng(17);
  const Pose current(RandomRotation(rng), Eigen::Vector3d(0, 0, 800));
  std::vector<double> angles;
  for (int i = 0; i < kDraws; ++i) {
    const Pose next = proposal.Propose(current, rng);
    angles.push_back(RotationAngleBetween(next.rotation(), current.rotation()));
  }
  const double d = testing::KolmogorovSmirnovStatistic(
      angles, [&](double r) { return MaxwellCdf(r, sigma_rad); });
  EXPECT_LT(d, testing::KolmogorovSmirnovThreshold1Percent(kDraws));
  // The same samples against the wrong sigma are rejected.
  const double d_wrong = testing::KolmogorovSmirnovStatistic(
      angles, [&](double r) { return MaxwellCdf(r, 1.2 * sigma_rad); });
  EXPECT_GT(d_wrong, testing::KolmogorovSmirnovThreshold1Percent(kDraws));
}

TEST(MetropolisProposalTest, TranslationStepsAreGaussianWithConfiguredSigma) {
  const double sigma_mm = 7.5;
  const MetropolisProposal proposal({0.1, sigma_mm});
  Rng rng(19);
  const Pose current(Eigen::Matrix3d::Identity(), Eigen::Vector3d(10, 20, 900));
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> steps;
    Rng axis_rng = rng.Fork(axis);
    for (int i = 0; i < kDraws; ++i) {
      steps.push_back(
          proposal.Propose(current, axis_rng).translation_mm()[axis] -
          current.translation_mm()[axis]);
    }
    const double d = testing::KolmogorovSmirnovStatistic(
        steps, [&](double x) { return NormalCdf(x, sigma_mm); });
    EXPECT_LT(d, testing::KolmogorovSmirnovThreshold1Percent(kDraws)) << axis;
  }
}

// Symmetry Q(H'|H) = Q(H|H'): the left increment R' R^T is distributed as
// its inverse (the Euler vector e as -e), so its mean log is zero and
// its log's covariance is sigma^2 I regardless of the current rotation.
TEST(MetropolisProposalTest, IncrementIsSymmetricAndIndependentOfCurrentPose) {
  const double sigma_rad = 0.15;
  const MetropolisProposal proposal({sigma_rad, 1.0});
  Rng rng(23);
  for (int trial = 0; trial < 3; ++trial) {
    const Pose current(RandomRotation(rng), Eigen::Vector3d(0, 0, 700));
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (int i = 0; i < kDraws; ++i) {
      const Pose next = proposal.Propose(current, rng);
      const Eigen::Vector3d e =
          SO3Log(next.rotation() * current.rotation().transpose());
      mean += e;
      second += e * e.transpose();
    }
    mean /= kDraws;
    second /= kDraws;
    // Standard error of the mean: sigma / sqrt(n) = 0.001; allow 5 of them.
    EXPECT_LT(mean.cwiseAbs().maxCoeff(), 5 * sigma_rad / std::sqrt(kDraws));
    const Eigen::Matrix3d expected =
        sigma_rad * sigma_rad * Eigen::Matrix3d::Identity();
    EXPECT_LT((second - expected).cwiseAbs().maxCoeff(),
              0.05 * sigma_rad * sigma_rad);
  }
}

TEST(MetropolisProposalTest, RejectsNegativeSigma) {
  EXPECT_THROW(MetropolisProposal({-1.0, 1.0}), Error);
}

}  // namespace
}  // namespace posesynth

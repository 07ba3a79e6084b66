#pragma once

#include <functional>
#include <vector>

#include "posesynth/core/metropolis_proposal.h"
#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"

namespace posesynth {

// Settings of the Metropolis chain of Krull et al. 2015, Sec. 3.4: "a total
// of 130 iterations, disregarding the samples from the first 30".
struct MetropolisConfig {
  ProposalSigmas sigmas;
  int num_steps = 130;
  int burn_in = 30;
  // 0: the sigmas as given (the paper). In (0, 1): during burn-in a common
  // scale s of both sigmas adapts toward this acceptance by Robbins-Monro,
  //   log s_{t+1} = log s_t + (a_t - target_acceptance) / sqrt(t),
  // a_t = min(1, exp(E(H_t) - E(H'))) the step's acceptance probability, and
  // stays fixed afterwards, so the kept samples come from one fixed
  // Metropolis kernel. posesynth's addition: sigmas that suit an untrained
  // network are far too wide once its energy has grown steep.
  double target_acceptance = 0.0;
};

// The states H_{burn_in+1} .. H_{num_steps} of one chain with their
// energies, and how many proposals were accepted over all steps.
struct MetropolisChain {
  std::vector<Pose> samples;
  std::vector<double> energies;
  int proposed = 0;
  int accepted = 0;
  int kept_accepted = 0;  // acceptances in the steps after burn-in

  double acceptance_rate() const {
    return proposed > 0 ? static_cast<double>(accepted) / proposed : 0.0;
  }
  // The acceptance of the steps whose states are kept (after burn-in).
  double kept_acceptance_rate() const {
    return samples.empty()
               ? 0.0
               : static_cast<double>(kept_accepted) / samples.size();
  }
};

// The Metropolis algorithm (Metropolis et al. 1953) for the Gibbs posterior
// p(H | x) = exp(-E(H)) / Z (Krull et al. 2015, Eq. 1 and Sec. 3.4):
//   H' ~ Q(. | H_t)  (MetropolisProposal: symmetric w.r.t. the Haar measure
//                     on SO(3) times the Lebesgue measure on R^3),
//   H_{t+1} = H'   with probability A = min(1, exp(E(H_t) - E(H'))),
//   H_{t+1} = H_t  otherwise.
// The chain's stationary density is exp(-E) relative to that product
// measure. A proposal of non-finite energy is rejected.
class MetropolisSampler {
 public:
  using EnergyFunction = std::function<double(const Pose&)>;

  // Throws posesynth::Error unless 0 <= burn_in < num_steps and
  // 0 <= target_acceptance < 1.
  explicit MetropolisSampler(const MetropolisConfig& config);

  // Runs num_steps steps from `initial` (energy E(initial) evaluated first).
  MetropolisChain Run(const EnergyFunction& energy, const Pose& initial,
                      Rng& rng) const;

  const MetropolisConfig& config() const { return config_; }

 private:
  MetropolisConfig config_;
  MetropolisProposal proposal_;
};

}  // namespace posesynth

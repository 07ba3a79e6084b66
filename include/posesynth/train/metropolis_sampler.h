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
};

// The states H_{burn_in+1} .. H_{num_steps} of one chain with their
// energies, and how many proposals were accepted over all steps.
struct MetropolisChain {
  std::vector<Pose> samples;
  std::vector<double> energies;
  int proposed = 0;
  int accepted = 0;

  double acceptance_rate() const {
    return proposed > 0 ? static_cast<double>(accepted) / proposed : 0.0;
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

  // Throws posesynth::Error unless 0 <= burn_in < num_steps.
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

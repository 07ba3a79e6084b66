#pragma once

#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"

namespace posesynth {

// The proposal Q(H' | H) of Krull et al. 2015, Sec. 3.4:
//   T' ~ N(T, sigma_T^2 I),   R' = exp(e) R  with  e ~ N(0, sigma_R^2 I).
// Q is symmetric: e and -e are equally likely and exp(-e) = exp(e)^-1, so the
// Metropolis acceptance is min(1, exp(E(H) - E(H'))).
struct ProposalSigmas {
  double rotation_rad = 0.0;
  double translation_mm = 0.0;
};

class MetropolisProposal {
 public:
  explicit MetropolisProposal(const ProposalSigmas& sigmas);

  Pose Propose(const Pose& current, Rng& rng) const;
  const ProposalSigmas& sigmas() const { return sigmas_; }

 private:
  ProposalSigmas sigmas_;
};

}  // namespace posesynth

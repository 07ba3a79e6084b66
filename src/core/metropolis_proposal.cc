#include "posesynth/core/metropolis_proposal.h"

#include <cmath>

#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"

namespace posesynth {

MetropolisProposal::MetropolisProposal(const ProposalSigmas& sigmas)
    : sigmas_(sigmas) {
  if (!(sigmas.rotation_rad >= 0.0) || !(sigmas.translation_mm >= 0.0) ||
      !std::isfinite(sigmas.rotation_rad) ||
      !std::isfinite(sigmas.translation_mm)) {
    throw Error("MetropolisProposal: sigmas must be finite and >= 0");
  }
}

Pose MetropolisProposal::Propose(const Pose& current, Rng& rng) const {
  Eigen::Vector3d euler_vector, step_mm;
  for (int i = 0; i < 3; ++i)
    euler_vector[i] = rng.Gaussian(0.0, sigmas_.rotation_rad);
  for (int i = 0; i < 3; ++i)
    step_mm[i] = rng.Gaussian(0.0, sigmas_.translation_mm);
  return Pose(SO3Exp(euler_vector) * current.rotation(),
              current.translation_mm() + step_mm);
}

}  // namespace posesynth

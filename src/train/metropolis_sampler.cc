#include "posesynth/train/metropolis_sampler.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

MetropolisSampler::MetropolisSampler(const MetropolisConfig& config)
    : config_(config), proposal_(config.sigmas) {
  if (config.burn_in < 0 || config.num_steps <= config.burn_in) {
    throw Error("MetropolisSampler: need 0 <= burn_in (" +
                std::to_string(config.burn_in) + ") < num_steps (" +
                std::to_string(config.num_steps) + ")");
  }
  if (!(config.target_acceptance >= 0.0 && config.target_acceptance < 1.0)) {
    throw Error("MetropolisSampler: target_acceptance " +
                std::to_string(config.target_acceptance) + " is not in [0, 1)");
  }
}

MetropolisChain MetropolisSampler::Run(const EnergyFunction& energy,
                                       const Pose& initial, Rng& rng) const {
  MetropolisChain chain;
  chain.samples.reserve(config_.num_steps - config_.burn_in);
  chain.energies.reserve(config_.num_steps - config_.burn_in);
  Pose current = initial;
  double current_energy = energy(initial);
  const bool adapt = config_.target_acceptance > 0.0;
  double log_scale = 0.0;
  MetropolisProposal proposal = proposal_;
  for (int t = 1; t <= config_.num_steps; ++t) {
    const Pose proposed = proposal.Propose(current, rng);
    const double proposed_energy = energy(proposed);
    ++chain.proposed;
    // Accept with probability min(1, exp(E(H_t) - E(H'))); the uniform is
    // drawn every step so that the random stream does not depend on E.
    const double u = rng.Uniform();
    const bool accept = std::isfinite(proposed_energy) &&
                        (proposed_energy <= current_energy ||
                         u < std::exp(current_energy - proposed_energy));
    if (adapt && t <= config_.burn_in) {
      const double probability =
          std::isfinite(proposed_energy)
              ? std::min(1.0, std::exp(current_energy - proposed_energy))
              : 0.0;
      log_scale += (probability - config_.target_acceptance) /
                   std::sqrt(static_cast<double>(t));
      const double scale = std::exp(log_scale);
      proposal = MetropolisProposal({config_.sigmas.rotation_rad * scale,
                                     config_.sigmas.translation_mm * scale});
    }
    if (accept) {
      current = proposed;
      current_energy = proposed_energy;
      ++chain.accepted;
    }
    if (t > config_.burn_in) {
      chain.kept_accepted += accept;
      chain.samples.push_back(current);
      chain.energies.push_back(current_energy);
    }
  }
  chain.sigma_scale = std::exp(log_scale);
  return chain;
}

}  // namespace posesynth

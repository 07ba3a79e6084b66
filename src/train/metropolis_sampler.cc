#include "posesynth/train/metropolis_sampler.h"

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
    // Accept with probability A = min(1, exp(E(H_t) - E(H'))), 0 where it is
    // undefined (E(H') not finite, E(H_t) not a number); the uniform is
    // drawn every step so that the random stream does not depend on E.
    double acceptance = 0.0;
    if (std::isfinite(proposed_energy)) {
      acceptance = proposed_energy <= current_energy
                       ? 1.0
                       : std::exp(current_energy - proposed_energy);
      if (std::isnan(acceptance)) acceptance = 0.0;
    }
    const double u = rng.Uniform();
    const bool accept = acceptance >= 1.0 || u < acceptance;
    if (adapt && t <= config_.burn_in) {
      log_scale += (acceptance - config_.target_acceptance) /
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
  return chain;
}

}  // namespace posesynth

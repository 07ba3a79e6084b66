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
}

MetropolisChain MetropolisSampler::Run(const EnergyFunction& energy,
                                       const Pose& initial, Rng& rng) const {
  MetropolisChain chain;
  chain.samples.reserve(config_.num_steps - config_.burn_in);
  chain.energies.reserve(config_.num_steps - config_.burn_in);
  Pose current = initial;
  double current_energy = energy(initial);
  for (int t = 1; t <= config_.num_steps; ++t) {
    const Pose proposed = proposal_.Propose(current, rng);
    const double proposed_energy = energy(proposed);
    ++chain.proposed;
    // Accept with probability min(1, exp(E(H_t) - E(H'))); the uniform is
    // drawn every step so that the random stream does not depend on E.
    const double u = rng.Uniform();
    const bool accept = std::isfinite(proposed_energy) &&
                        (proposed_energy <= current_energy ||
                         u < std::exp(current_energy - proposed_energy));
    if (accept) {
      current = proposed;
      current_energy = proposed_energy;
      ++chain.accepted;
    }
    if (t > config_.burn_in) {
      chain.samples.push_back(current);
      chain.energies.push_back(current_energy);
    }
  }
  return chain;
}

}  // namespace posesynth

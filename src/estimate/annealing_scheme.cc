#include "posesynth/estimate/annealing_scheme.h"

#include <algorithm>
#include <cmath>

#include "posesynth/core/error.h"

namespace posesynth {

namespace {

constexpr double kPi = 3.14159265358979323846;

// a (b / a)^fraction, the geometric schedule.
double Geometric(double a, double b, double fraction) {
  return a * std::pow(b / a, fraction);
}

}  // namespace

void AnnealingOptions::Validate() const {
  if (num_chains < 1) throw Error("AnnealingOptions: num_chains must be >= 1");
  if (steps < 1) throw Error("AnnealingOptions: steps must be >= 1");
  if (!(initial_temperature > 0.0) || !(final_temperature > 0.0))
    throw Error("AnnealingOptions: temperatures must be > 0");
  if (!(initial_sigmas.rotation_rad > 0.0) ||
      !(initial_sigmas.translation_mm > 0.0) ||
      !(final_sigmas.rotation_rad > 0.0) ||
      !(final_sigmas.translation_mm > 0.0))
    throw Error("AnnealingOptions: proposal sigmas must be > 0");
  if (!(min_separation_diameters >= 0.0) || !(min_separation_deg >= 0.0))
    throw Error("AnnealingOptions: separations must be >= 0");
}

AnnealingScheme::AnnealingScheme(const AnnealingOptions& options,
                                 const CeresRefinementOptions& ceres_options)
    : options_(options), ceres_(ceres_options) {
  options_.Validate();
}

std::vector<int> AnnealingScheme::DistinctStarts(
    const std::vector<ScoredPose>& hypotheses, double diameter_mm) const {
  std::vector<int> starts;
  for (int i = 0; i < static_cast<int>(hypotheses.size()) &&
                  static_cast<int>(starts.size()) < options_.num_chains;
       ++i) {
    const Pose& candidate = hypotheses[i].pose;
    bool distinct = true;
    for (const int j : starts) {
      const Pose& taken = hypotheses[j].pose;
      const double distance_mm =
          (candidate.translation_mm() - taken.translation_mm()).norm();
      const double angle_deg =
          RotationAngleBetween(candidate.rotation(), taken.rotation()) * 180.0 /
          kPi;
      if (distance_mm <= options_.min_separation_diameters * diameter_mm &&
          angle_deg <= options_.min_separation_deg) {
        distinct = false;
        break;
      }
    }
    if (distinct) starts.push_back(i);
  }
  return starts;
}

ScoredPose AnnealingScheme::Refine(const Observation& observation,
                                   Energy& energy,
                                   const std::vector<ScoredPose>& hypotheses,
                                   Rng& rng) {
  if (hypotheses.empty())
    throw Error("AnnealingScheme: no hypotheses to refine");
  if (observation.model == nullptr)
    throw Error("AnnealingScheme: observation has no object model");
  const std::vector<int> starts =
      DistinctStarts(hypotheses, observation.model->info.diameter_mm);

  // Temperature unit: the spread of the hypotheses' energies.
  std::vector<double> energies;
  for (const ScoredPose& h : hypotheses) energies.push_back(h.energy);
  std::nth_element(energies.begin(), energies.begin() + energies.size() / 2,
                   energies.end());
  double spread = energies[energies.size() / 2] - hypotheses.front().energy;
  if (!(spread > 0.0))
    spread = std::max(1e-9, 0.01 * std::abs(hypotheses.front().energy));
  const double t0 = options_.initial_temperature * spread;
  const double t1 = options_.final_temperature * spread;

  std::vector<ScoredPose> chains;
  for (const int i : starts) chains.push_back(hypotheses[i]);
  ScoredPose best = hypotheses.front();
  std::vector<Pose> proposals(chains.size());
  for (int s = 0; s < options_.steps; ++s) {
    const double fraction = options_.steps == 1
                                ? 1.0
                                : static_cast<double>(s) / (options_.steps - 1);
    const double temperature = Geometric(t0, t1, fraction);
    const MetropolisProposal proposal(
        {Geometric(options_.initial_sigmas.rotation_rad,
                   options_.final_sigmas.rotation_rad, fraction),
         Geometric(options_.initial_sigmas.translation_mm,
                   options_.final_sigmas.translation_mm, fraction)});
    for (size_t c = 0; c < chains.size(); ++c)
      proposals[c] = proposal.Propose(chains[c].pose, rng);
    const std::vector<double> proposed =
        energy.EvaluateBatch(observation, proposals);
    for (size_t c = 0; c < chains.size(); ++c) {
      if (!std::isfinite(proposed[c])) continue;
      const double log_acceptance =
          (chains[c].energy - proposed[c]) / temperature;
      if (log_acceptance >= 0.0 || rng.Uniform() < std::exp(log_acceptance))
        chains[c] = {proposals[c], proposed[c]};
      if (chains[c].energy < best.energy) best = chains[c];
    }
  }
  const CeresRefinementResult polished =
      ceres_.Refine(observation, energy, best);
  return polished.pose.energy < best.energy ? polished.pose : best;
}

}  // namespace posesynth

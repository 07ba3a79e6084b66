#include "posesynth/energy/mean_energy.h"

#include <cmath>
#include <string>
#include <utility>

#include "posesynth/core/error.h"

namespace posesynth {

MeanEnergy::MeanEnergy(std::vector<std::unique_ptr<Energy>> experts)
    : MeanEnergy(std::move(experts), {}) {}

MeanEnergy::MeanEnergy(std::vector<std::unique_ptr<Energy>> experts,
                       std::vector<double> weights)
    : experts_(std::move(experts)),
      weights_(std::move(weights)),
      collected_(experts_.size()) {
  if (experts_.empty()) throw Error("MeanEnergy: no energies to average");
  if (weights_.empty()) {
    weights_.assign(experts_.size(),
                    1.0 / static_cast<double>(experts_.size()));
  }
  if (weights_.size() != experts_.size()) {
    throw Error("MeanEnergy: " + std::to_string(weights_.size()) +
                " weights for " + std::to_string(experts_.size()) +
                " energies");
  }
  for (size_t i = 0; i < experts_.size(); ++i) {
    if (!experts_[i]) throw Error("MeanEnergy: a null energy");
    if (!std::isfinite(weights_[i]) || weights_[i] < 0.0) {
      throw Error("MeanEnergy: weight " + std::to_string(weights_[i]) +
                  " is not a finite number >= 0");
    }
    collected_[i] = experts_[i]->cost();
  }
}

double MeanEnergy::Evaluate(const Observation& observation, const Pose& pose) {
  double sum = 0.0;
  for (size_t i = 0; i < experts_.size(); ++i) {
    sum += weights_[i] * experts_[i]->Evaluate(observation, pose);
  }
  CollectCost();
  return sum;
}

std::vector<double> MeanEnergy::EvaluateBatch(const Observation& observation,
                                              const std::vector<Pose>& poses) {
  std::vector<double> sum(poses.size(), 0.0);
  for (size_t i = 0; i < experts_.size(); ++i) {
    const std::vector<double> energies =
        experts_[i]->EvaluateBatch(observation, poses);
    for (size_t k = 0; k < poses.size(); ++k) {
      sum[k] += weights_[i] * energies[k];
    }
  }
  CollectCost();
  return sum;
}

void MeanEnergy::CollectCost() {
  for (size_t i = 0; i < experts_.size(); ++i) {
    const EnergyCost& now = experts_[i]->cost();
    cost_.evaluations += now.evaluations - collected_[i].evaluations;
    cost_.renders += now.renders - collected_[i].renders;
    collected_[i] = now;
  }
}

}  // namespace posesynth

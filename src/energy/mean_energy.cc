#include "posesynth/energy/mean_energy.h"

#include <utility>

#include "posesynth/core/error.h"

namespace posesynth {

MeanEnergy::MeanEnergy(std::vector<std::unique_ptr<Energy>> experts)
    : experts_(std::move(experts)), collected_(experts_.size()) {
  if (experts_.empty()) throw Error("MeanEnergy: no energies to average");
  for (size_t i = 0; i < experts_.size(); ++i) {
    if (!experts_[i]) throw Error("MeanEnergy: a null energy");
    collected_[i] = experts_[i]->cost();
  }
}

double MeanEnergy::Evaluate(const Observation& observation, const Pose& pose) {
  double sum = 0.0;
  for (const std::unique_ptr<Energy>& expert : experts_) {
    sum += expert->Evaluate(observation, pose);
  }
  CollectCost();
  return sum / static_cast<double>(experts_.size());
}

std::vector<double> MeanEnergy::EvaluateBatch(const Observation& observation,
                                              const std::vector<Pose>& poses) {
  std::vector<double> mean(poses.size(), 0.0);
  for (const std::unique_ptr<Energy>& expert : experts_) {
    const std::vector<double> energies =
        expert->EvaluateBatch(observation, poses);
    for (size_t k = 0; k < poses.size(); ++k) mean[k] += energies[k];
  }
  for (double& energy : mean) energy /= static_cast<double>(experts_.size());
  CollectCost();
  return mean;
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

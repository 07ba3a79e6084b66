#pragma once

#include <memory>
#include <vector>

#include "posesynth/energy/energy.h"

namespace posesynth {

// posesynth's ensemble of energies, not in the paper: the mean of n
// energies,
//   E(H) = 1/n sum_i E_i(H),   so   exp(-E) = prod_i exp(-E_i)^(1/n),
// the geometric mean of the experts' densities: a pose scores low only
// where the experts agree that it explains the observation. For networks
// trained alike whose errors differ (docs/cnn_energy.md, "Two networks as
// one energy"). With weights w_i, E(H) = sum_i w_i E_i(H): a product of
// experts whose densities enter with the exponents w_i (an energy plus a
// weighted term, such as the consensus of consensus_energy.h). Its cost is
// the sum of the experts' costs.
class MeanEnergy : public Energy {
 public:
  // Throws posesynth::Error without experts or with a null one.
  explicit MeanEnergy(std::vector<std::unique_ptr<Energy>> experts);
  // The weighted sum (no weights: the mean). Throws posesynth::Error as
  // above, and unless there is one finite weight >= 0 per expert.
  MeanEnergy(std::vector<std::unique_ptr<Energy>> experts,
             std::vector<double> weights);

  double Evaluate(const Observation& observation, const Pose& pose) override;
  std::vector<double> EvaluateBatch(const Observation& observation,
                                    const std::vector<Pose>& poses) override;

  const std::vector<std::unique_ptr<Energy>>& experts() const {
    return experts_;
  }

 private:
  // Adds to cost_ what the experts have spent since the last call.
  void CollectCost();

  std::vector<std::unique_ptr<Energy>> experts_;
  std::vector<double> weights_;
  std::vector<EnergyCost> collected_;  // the experts' costs at the last call
};

}  // namespace posesynth

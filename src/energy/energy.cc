#include "posesynth/energy/energy.h"

namespace posesynth {

std::vector<double> Energy::EvaluateBatch(const Observation& observation,
                                          const std::vector<Pose>& poses) {
  std::vector<double> energies;
  energies.reserve(poses.size());
  for (const Pose& pose : poses)
    energies.push_back(Evaluate(observation, pose));
  return energies;
}

}  // namespace posesynth

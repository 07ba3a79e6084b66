#include "posesynth/estimate/ceres_scheme.h"

#include <algorithm>

#include "posesynth/core/error.h"

namespace posesynth {

CeresScheme::CeresScheme(const CeresRefinementOptions& options, int num_starts)
    : refinement_(options), num_starts_(num_starts) {
  if (num_starts < 1) throw Error("CeresScheme: num_starts must be >= 1");
}

ScoredPose CeresScheme::Refine(const Observation& observation, Energy& energy,
                               const std::vector<ScoredPose>& hypotheses,
                               Rng&) {
  if (hypotheses.empty()) throw Error("CeresScheme: no hypotheses to refine");
  ScoredPose best = hypotheses.front();
  const int starts = std::min<int>(num_starts_, hypotheses.size());
  for (int i = 0; i < starts; ++i) {
    const CeresRefinementResult result =
        refinement_.Refine(observation, energy, hypotheses[i]);
    if (result.pose.energy < best.energy) best = result.pose;
  }
  return best;
}

ChainedScheme::ChainedScheme(std::unique_ptr<RefinementScheme> first,
                             std::unique_ptr<RefinementScheme> second)
    : first_(std::move(first)), second_(std::move(second)) {
  if (first_ == nullptr || second_ == nullptr)
    throw Error("ChainedScheme: both schemes must be given");
}

std::string ChainedScheme::name() const {
  return first_->name() + "+" + second_->name();
}

ScoredPose ChainedScheme::Refine(const Observation& observation, Energy& energy,
                                 const std::vector<ScoredPose>& hypotheses,
                                 Rng& rng) {
  if (hypotheses.empty()) throw Error("ChainedScheme: no hypotheses to refine");
  std::vector<ScoredPose> starts;
  starts.reserve(hypotheses.size() + 1);
  starts.push_back(first_->Refine(observation, energy, hypotheses, rng));
  starts.insert(starts.end(), hypotheses.begin(), hypotheses.end());
  std::stable_sort(starts.begin(), starts.end(),
                   [](const ScoredPose& a, const ScoredPose& b) {
                     return a.energy < b.energy;
                   });
  return second_->Refine(observation, energy, starts, rng);
}

}  // namespace posesynth

#include "posesynth/train/inference_chain_start.h"

namespace posesynth {

void AddSearchCandidate(const Pose& pose, const Pose& truth,
                        const PoseErrors& errors, size_t wrong_wanted,
                        size_t right_wanted,
                        MaximumLikelihoodTrainer::ChainStart* start) {
  const bool correct = errors.IsCorrect(pose, truth);
  std::vector<Pose>& list =
      correct ? start->right_candidates : start->wrong_candidates;
  if (list.size() < (correct ? right_wanted : wrong_wanted)) {
    list.push_back(pose);
  }
}

InferenceChainStarts::InferenceChainStarts(
    PoseEstimator& estimator, const std::vector<TrainingInstance>& instances,
    size_t wrong_wanted, size_t right_wanted)
    : estimator_(estimator),
      instances_(instances),
      wrong_wanted_(wrong_wanted),
      right_wanted_(right_wanted) {}

MaximumLikelihoodTrainer::ChainStart InferenceChainStarts::Start(int example,
                                                                 Rng& rng) {
  const TrainingInstance& instance = instances_[example];
  MaximumLikelihoodTrainer::ChainStart start{instance.truth, {}, {}};
  const std::vector<ScoredPose> hypotheses =
      estimator_.ScoredHypotheses(instance.observation, rng);
  if (hypotheses.empty()) {
    ++num_started_at_truth_;
    return start;
  }
  start.pose = estimator_.Refine(instance.observation, hypotheses, rng).pose;
  // Each candidate costs an ADD (ADD-S) of the pose: stop once both lists
  // hold what is wanted (at once where nothing is).
  const auto both_full = [&] {
    return start.wrong_candidates.size() >= wrong_wanted_ &&
           start.right_candidates.size() >= right_wanted_;
  };
  const PoseErrors& errors = *instance.object->errors;
  if (!both_full()) {
    AddSearchCandidate(start.pose, instance.truth, errors, wrong_wanted_,
                       right_wanted_, &start);
  }
  for (const ScoredPose& hypothesis : hypotheses) {
    if (both_full()) break;
    AddSearchCandidate(hypothesis.pose, instance.truth, errors, wrong_wanted_,
                       right_wanted_, &start);
  }
  return start;
}

MaximumLikelihoodTrainer::ChainInitializer InferenceChainStarts::Initializer() {
  return [this](int example, Rng& rng) { return Start(example, rng); };
}

}  // namespace posesynth

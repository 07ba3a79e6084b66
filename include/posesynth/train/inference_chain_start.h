#pragma once

#include <cstddef>
#include <vector>

#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/train/maximum_likelihood_trainer.h"
#include "posesynth/train/training_instance.h"

namespace posesynth {

// Adds `pose`, one of the search's poses on an image with ground truth
// `truth`, to start's right_candidates when errors.IsCorrect calls it
// correct and to its wrong_candidates otherwise, unless that list already
// holds right_wanted (wrong_wanted) poses.
void AddSearchCandidate(const Pose& pose, const Pose& truth,
                        const PoseErrors& errors, size_t wrong_wanted,
                        size_t right_wanted,
                        MaximumLikelihoodTrainer::ChainStart* start);

// The chain starts of Krull et al. 2015, Sec. 3.4 ("Initialization"): the
// chain on a training image starts at the inference result with the current
// weights (the estimator's scored hypotheses, refined); an image without
// any hypothesis starts at its ground truth. The search's poses come along
// as the start's candidates (TrainerConfig::search_negatives and
// search_positives): the estimate, then the hypotheses lowest energy first,
// each added by AddSearchCandidate, up to wrong_wanted wrong and
// right_wanted correct ones.
class InferenceChainStarts {
 public:
  // Refers to the estimator (whose energy holds the current weights) and
  // the instances, which the caller keeps alive.
  InferenceChainStarts(PoseEstimator& estimator,
                       const std::vector<TrainingInstance>& instances,
                       size_t wrong_wanted, size_t right_wanted);

  // The start on instances[example], drawing from rng.
  MaximumLikelihoodTrainer::ChainStart Start(int example, Rng& rng);
  // Start as the trainer's ChainInitializer; refers to this object.
  MaximumLikelihoodTrainer::ChainInitializer Initializer();

  // The starts so far at the ground truth (no hypothesis).
  int num_started_at_truth() const { return num_started_at_truth_; }

 private:
  PoseEstimator& estimator_;
  const std::vector<TrainingInstance>& instances_;
  size_t wrong_wanted_;
  size_t right_wanted_;
  int num_started_at_truth_ = 0;
};

}  // namespace posesynth

#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "posesynth/core/rng.h"
#include "posesynth/estimate/dataset_estimation.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/eval/evaluation.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/train/maximum_likelihood_trainer.h"

namespace posesynth {

// The validation set of Krull et al. 2015, Sec. 4.2 ("100 randomly selected
// frames"): frames drawn once, their instances of the validation objects,
// and how the estimates on them are evaluated.
struct ValidationSet {
  // The drawn frames that show a validation object, in split order, each
  // with those instances selected (gt_indices).
  std::vector<FrameToRun> frames;
  // The split, the objects and the drawn images.
  EvaluationOptions evaluation;
  size_t num_instances = 0;
};

// Draws max_images frames of the split (0: every frame) by shuffling its
// frame list with draw, keeps those that show an instance of obj_ids, and
// selects those instances. Throws posesynth::Error naming the split when
// no drawn image shows any of the objects.
ValidationSet DrawValidationSet(const BopDataset& dataset,
                                const std::string& split,
                                const std::vector<int>& obj_ids, int max_images,
                                Rng& draw);

// The percent of the set's instances estimated correctly (eval's criterion)
// by the estimators of make_thread, run by EstimateDataset (the forest
// predicts each frame again) with `seed`; inputs name the dataset, split,
// forest and models.
Validation ValidateOnSet(const DatasetRunInputs& inputs,
                         const ValidationSet& set, uint64_t seed,
                         const EstimatorThreadFactory& make_thread);

}  // namespace posesynth

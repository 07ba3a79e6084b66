#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "posesynth/eval/pose_errors.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {

// An object the CNN energy is trained or validated on: its model (what the
// energy renders), the eval mesh that judges a pose of it (which of the
// search's poses are correct, Krull et al. 2015, Sec. 4.1), its id.
struct TrainingObject {
  int obj_id = 0;
  ObjectModel model;
  std::unique_ptr<PoseErrors> errors;
};

// The objects obj_ids of the dataset, by id. Throws posesynth::Error naming
// --<flag_name> (the setting that listed them) when obj_ids is empty, and
// the dataset's errors for a model that does not load.
std::map<int, TrainingObject> LoadTrainingObjects(
    const BopDataset& dataset, const std::vector<int>& obj_ids,
    const std::string& flag_name);

}  // namespace posesynth

#include "posesynth/train/training_object.h"

#include "posesynth/core/error.h"

namespace posesynth {

std::map<int, TrainingObject> LoadTrainingObjects(
    const BopDataset& dataset, const std::vector<int>& obj_ids,
    const std::string& flag_name) {
  if (obj_ids.empty()) throw Error("--" + flag_name + " names no object");
  std::map<int, TrainingObject> objects;
  for (int obj_id : obj_ids) {
    TrainingObject& object = objects[obj_id];
    object.obj_id = obj_id;
    object.model = dataset.LoadModel(obj_id);
    object.errors = std::make_unique<PoseErrors>(dataset.LoadEvalModel(obj_id));
  }
  return objects;
}

}  // namespace posesynth

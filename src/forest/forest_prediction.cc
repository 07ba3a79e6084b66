#include "posesynth/forest/forest_prediction.h"

#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

const ObjectPrediction& ForestPrediction::ForObject(int obj_id) const {
  for (const ObjectPrediction& object : objects) {
    if (object.obj_id == obj_id) return object;
  }
  throw Error("forest prediction: the forest was not trained for object " +
              std::to_string(obj_id));
}

}  // namespace posesynth

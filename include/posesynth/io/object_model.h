#pragma once

#include "posesynth/io/mesh.h"
#include "posesynth/io/models_info.h"

namespace posesynth {

// A known object: its full mesh (for metrics) and its models_info entry
// (BopDataset::LoadModel).
struct ObjectModel {
  int obj_id = 0;
  Mesh mesh;
  ModelInfo info;
};

}  // namespace posesynth

#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "posesynth/core/pose.h"

namespace posesynth {

// A continuous rotational symmetry of BOP's models_info.json: rotation by
// any angle about `axis` through `offset_mm`.
struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();
};

// One entry of BOP's models_info.json.
struct ModelInfo {
  double diameter_mm = 0.0;
  Eigen::Vector3d min_mm = Eigen::Vector3d::Zero();   // min_x, min_y, min_z
  Eigen::Vector3d size_mm = Eigen::Vector3d::Zero();  // size_x, size_y, size_z
  std::vector<Pose> symmetries_discrete;  // 4x4 row-major in the file
  std::vector<ContinuousSymmetry> symmetries_continuous;

  bool IsSymmetric() const {
    return !symmetries_discrete.empty() || !symmetries_continuous.empty();
  }
};

using ModelsInfo = std::map<int, ModelInfo>;  // by obj_id

// Throws posesynth::Error naming the file, the object and the key at fault.
// diameter, min_* and size_* are required; symmetries optional. Rotations of
// symmetries_discrete are replaced by the nearest rotation (|R^T R - I| <=
// 1e-2 accepted), continuous axes normalised to unit length.
ModelsInfo ReadModelsInfo(const std::string& path);
void WriteModelsInfo(const std::string& path, const ModelsInfo& models_info);

}  // namespace posesynth

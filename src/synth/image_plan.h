#pragma once

// What the generator (dataset_generator.h) renders for one image: library
// meshes placed in the camera frame, and the draws that place them.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace generation {

// The label of the table and backdrop planes; walls take the labels below
// it. Never an instance (instances are labelled 1..num_instances).
constexpr uint16_t kBackgroundLabel = 65535;

// One object in an image: a library mesh at a pose in the camera frame.
struct Placement {
  int library_index = 0;
  Pose pose;  // object to camera (or to world, before the camera is chosen)
  uint16_t label = 0;
  int texture = -1;  // PhotoTextures index, or -1: the mesh's own colours
  double texture_mm = 0.0;
  double albedo = 1.0;
};

// What one image shows; instances are the first num_instances placements,
// labelled 1..num_instances.
struct ImagePlan {
  int scene_id = 0;
  int im_id = 0;
  std::vector<Placement> placements;
  int num_instances = 0;
};

// One of `items`, uniformly.
int Pick(const std::vector<int>& items, Rng& rng);

// A rotation whose third column (the plane's normal) is `normal`, with a
// random spin about it.
Eigen::Matrix3d RotationWithNormal(const Eigen::Vector3d& normal, Rng& rng);

}  // namespace generation
}  // namespace posesynth

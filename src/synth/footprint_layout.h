#pragma once

// The table of a generated test scene (dataset_generator.h): objects in
// stable resting poses whose footprints on the table do not collide.

#include <vector>

#include "image_plan.h"
#include "mesh_library.h"
#include "posesynth/core/rng.h"
#include "posesynth/synth/dataset_generator.h"

namespace posesynth {
namespace generation {

// A test scene: objects resting on the table z = 0 (world frame, z up).
struct TableScene {
  std::vector<Placement> objects;  // poses object to world; targets first
  int num_targets = 0;
  double radius_mm = 0.0;  // of the disc that holds the footprints
};

// Targets and distractors in stable resting poses (RestingRotation from a
// random rotation, random yaw), sitting on the plane, with footprints
// (convex hulls of the projections onto the table) that do not overlap, so
// no two objects interpenetrate. The footprints fill a fraction
// 0.15 + 0.45 occlusion_level (at most 0.7) of their disc: denser tables
// occlude more.
TableScene ArrangeTable(const GeneratorConfig& config,
                        const MeshLibrary& library, Rng& rng);

}  // namespace generation
}  // namespace posesynth

#pragma once

// Where the generator's camera (dataset_generator.h) looks from: the view
// of each train and test image, as placements in the camera frame.

#include "footprint_layout.h"
#include "image_plan.h"
#include "mesh_library.h"
#include "posesynth/core/rng.h"
#include "posesynth/synth/dataset_generator.h"

namespace posesynth {
namespace generation {

// Train image: the target alone at a pose from the view sphere, clutter
// behind it, a textured plane behind everything.
ImagePlan PlanTrainImage(const GeneratorConfig& config,
                         const MeshLibrary& library, int target, Rng& rng);

// Test image: a camera above the table looking at its centre (jittered),
// far enough for the central 70% of the disc of objects to fit the
// narrower field of view (objects at the rim may be cut by the border).
ImagePlan PlanTestImage(const GeneratorConfig& config, const TableScene& scene,
                        Rng& rng);

}  // namespace generation
}  // namespace posesynth

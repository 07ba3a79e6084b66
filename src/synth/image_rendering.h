#pragma once

// One generated image (dataset_generator.h) rendered, degraded by the
// sensor models and written in the BOP layout.

#include <string>
#include <vector>

#include "image_plan.h"
#include "mesh_library.h"
#include "posesynth/core/rng.h"
#include "posesynth/io/bop_scene.h"
#include "posesynth/render/renderer.h"
#include "posesynth/synth/dataset_generator.h"

namespace posesynth {
namespace generation {

// What one rendered image contributes to its scene's JSON files.
struct ImageRecord {
  std::vector<GroundTruthInstance> gt;
  std::vector<InstanceInfo> info;
};

// <root>/<split>/<scene_id:06d>
std::string SceneDir(const std::string& root, const std::string& split,
                     int scene_id);

// Renders, degrades and writes one image into scene_dir: rgb, depth, mask,
// mask_visib. mesh_ids: the renderer's ids of the library's meshes.
ImageRecord RenderImage(const GeneratorConfig& config,
                        const MeshLibrary& library,
                        const std::vector<int>& mesh_ids, Renderer& renderer,
                        const ImagePlan& plan, const std::string& scene_dir,
                        Rng& rng);

}  // namespace generation
}  // namespace posesynth

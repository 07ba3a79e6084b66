#pragma once

// The generator's meshes (dataset_generator.h): the target objects, the
// distractors and the planes of a run, loaded once and uploaded to every
// renderer in the same order.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "posesynth/core/rng.h"
#include "posesynth/io/mesh.h"
#include "posesynth/io/models_info.h"
#include "posesynth/synth/dataset_generator.h"
#include "posesynth/synth/photo_textures.h"

namespace posesynth {
namespace generation {

// A mesh the generator can place, with what placing it needs.
struct SceneMesh {
  int obj_id = 0;  // 0 for generated distractors and planes
  Mesh mesh;
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  double radius_mm = 0.0;  // of the bounding sphere about the origin
};

// Every mesh of a run, in upload order: targets, distractors, planes.
struct MeshLibrary {
  std::vector<SceneMesh> meshes;
  std::vector<int> targets;      // indices into meshes
  std::vector<int> distractors;  // real distractor models and primitives
  std::vector<int> planes;
  ModelsInfo target_info;
  // With GeneratorConfig::texture_paths: the photographs, a white plane and
  // white boxes to be textured with them.
  std::unique_ptr<PhotoTextures> textures;
  int white_plane = -1;
  std::vector<int> white_boxes;
};

// The targets of config.obj_ids (all of models_info.json if empty) and the
// models of the distractor roots, decimated to config.max_render_triangles;
// random primitives, textured planes and, with photographs, white planes
// and boxes, drawn from rng.Fork(1 << 62). Throws posesynth::Error for an
// empty models_root or an object models_info.json does not list.
MeshLibrary LoadLibrary(const GeneratorConfig& config, const Rng& rng);

}  // namespace generation
}  // namespace posesynth

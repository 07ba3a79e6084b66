#include "mesh_library.h"

#include <algorithm>
#include <string>
#include <utility>

#include "posesynth/core/error.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/synth/primitive_meshes.h"
#include "posesynth/synth/resting_pose.h"

namespace posesynth {
namespace generation {

namespace {

constexpr uint64_t kPoolStream = 1ULL << 62;  // primitives and textures
constexpr float kPlaneSizeMm = 4000.0f;
constexpr int kPlaneCells = 128;

// Every vertex white: the render's colour is then the shading alone.
Mesh Whitened(Mesh mesh) {
  for (Eigen::Vector3f& color : mesh.colors) color.setOnes();
  return mesh;
}

SceneMesh MakeSceneMesh(int obj_id, Mesh mesh, int max_triangles) {
  SceneMesh m;
  m.obj_id = obj_id;
  m.mesh = max_triangles > 0 ? Decimate(mesh, max_triangles) : std::move(mesh);
  m.center_of_mass = CenterOfMass(m.mesh);
  for (const Eigen::Vector3f& v : m.mesh.vertices_mm) {
    m.radius_mm = std::max(m.radius_mm, static_cast<double>(v.norm()));
  }
  return m;
}

}  // namespace

MeshLibrary LoadLibrary(const GeneratorConfig& config, const Rng& rng) {
  MeshLibrary library;
  if (config.models_root.empty()) {
    throw Error("GeneratorConfig: models_root is empty");
  }
  BopDataset targets_root(config.models_root);
  const ModelsInfo& info = targets_root.models_info();
  std::vector<int> obj_ids = config.obj_ids;
  if (obj_ids.empty()) {
    for (const auto& entry : info) obj_ids.push_back(entry.first);
  }
  for (int obj_id : obj_ids) {
    if (!info.count(obj_id)) {
      throw Error(config.models_root + "/models/models_info.json: no object " +
                  std::to_string(obj_id));
    }
    library.target_info[obj_id] = info.at(obj_id);
    library.targets.push_back(static_cast<int>(library.meshes.size()));
    library.meshes.push_back(
        MakeSceneMesh(obj_id, ReadMesh(targets_root.ModelPath(obj_id)),
                      config.max_render_triangles));
  }
  for (const std::string& root : config.distractor_roots) {
    BopDataset distractor_root(root);
    for (const auto& entry : distractor_root.models_info()) {
      library.distractors.push_back(static_cast<int>(library.meshes.size()));
      library.meshes.push_back(
          MakeSceneMesh(0, ReadMesh(distractor_root.ModelPath(entry.first)),
                        config.max_render_triangles));
    }
  }
  Rng pool = rng.Fork(kPoolStream);
  for (int i = 0; i < config.num_primitives; ++i) {
    library.distractors.push_back(static_cast<int>(library.meshes.size()));
    library.meshes.push_back(MakeSceneMesh(0, MakeRandomPrimitive(pool), 0));
  }
  for (int i = 0; i < std::max(1, config.num_background_textures); ++i) {
    library.planes.push_back(static_cast<int>(library.meshes.size()));
    library.meshes.push_back(MakeSceneMesh(
        0, MakeTexturedPlane(kPlaneSizeMm, kPlaneCells, pool), 0));
  }
  if (!config.texture_paths.empty()) {
    library.textures = std::make_unique<PhotoTextures>(config.texture_paths);
    library.white_plane = static_cast<int>(library.meshes.size());
    library.meshes.push_back(MakeSceneMesh(
        0, Whitened(MakeTexturedPlane(kPlaneSizeMm, kPlaneCells, pool)), 0));
    // Books, boxes and screens: edges 40-450 mm, 16 sizes.
    for (int i = 0; i < 16; ++i) {
      const Eigen::Vector3f size(static_cast<float>(pool.Uniform(40, 450)),
                                 static_cast<float>(pool.Uniform(40, 450)),
                                 static_cast<float>(pool.Uniform(20, 350)));
      library.white_boxes.push_back(static_cast<int>(library.meshes.size()));
      library.meshes.push_back(MakeSceneMesh(
          0, Whitened(MakeBox(size, Eigen::Vector3f::Ones(), pool)), 0));
    }
  }
  return library;
}

}  // namespace generation
}  // namespace posesynth

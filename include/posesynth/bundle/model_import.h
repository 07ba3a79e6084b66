#pragma once

#include <string>
#include <vector>

#include "posesynth/bundle/model_bundle.h"
#include "posesynth/io/mesh_import.h"

namespace posesynth {

// What posesynth_train_models starts from.
struct ModelImportOptions {
  // A BOP models/ folder (obj_XXXXXX.ply + models_info.json, whose
  // diameters and symmetries are kept), or a folder of mesh files of any
  // format assimp reads, numbered 1, 2, ... in sorted file order.
  std::string models_dir;
  MeshUnit unit = MeshUnit::kMillimetre;  // plain meshes only (BOP is mm)
  std::vector<int> obj_ids;               // empty: all
  // Meshes above this are decimated in models/ (what is rendered) and kept
  // whole in models_eval/ (what is measured).
  int max_render_triangles = 50000;
};

// One imported object.
struct ImportedObject {
  BundleObject object;
  std::string source;        // the mesh file it came from
  std::string color_source;  // ImportedMesh::color_source
  int triangles = 0;         // of the full mesh
  int render_triangles = 0;  // in models/
  bool symmetric = false;
  std::string warning;  // UnitWarning's, or empty
};

// Whether dir is a BOP models/ folder (it holds models_info.json and
// obj_XXXXXX.ply files).
bool IsBopModelsDir(const std::string& dir);

// Writes root/models/ and root/models_eval/ in the BOP layout (meshes as
// binary PLY, models_info.json with the computed diameters and boxes where
// the source gives none), each file atomically. Throws posesynth::Error
// naming the file at fault: a folder without meshes, a mesh that does not
// load, has no faces or all its vertices at one point, an asked-for id
// that is not there.
std::vector<ImportedObject> ImportModels(const ModelImportOptions& options,
                                         const std::string& root);

}  // namespace posesynth

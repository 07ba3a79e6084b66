#include "posesynth/bundle/model_import.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>

#include "posesynth/core/error.h"
#include "posesynth/io/mesh.h"
#include "posesynth/io/model_info_from_mesh.h"
#include "posesynth/io/models_info.h"
#include "posesynth/io/ply_writer.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

std::string BopMeshName(int obj_id) {
  char name[32];
  std::snprintf(name, sizeof(name), "obj_%06d.ply", obj_id);
  return name;
}

// The mesh files of a plain folder, sorted: extensions assimp reads that
// hold meshes (texture images and material files are not meshes).
std::vector<fs::path> MeshFiles(const std::string& dir) {
  static const std::vector<std::string> kExtensions = {
      ".ply", ".obj", ".stl", ".off", ".gltf", ".glb",
      ".fbx", ".dae", ".3ds", ".x3d", ".wrl"};
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (std::find(kExtensions.begin(), kExtensions.end(), extension) !=
        kExtensions.end()) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

bool IsBopModelsDir(const std::string& dir) {
  if (!fs::is_regular_file(fs::path(dir) / "models_info.json")) return false;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("obj_", 0) == 0 && entry.path().extension() == ".ply") {
      return true;
    }
  }
  return false;
}

std::vector<ImportedObject> ImportModels(const ModelImportOptions& options,
                                         const std::string& root) {
  if (!fs::is_directory(options.models_dir)) {
    throw Error(options.models_dir + ": no such models folder");
  }
  const bool bop = IsBopModelsDir(options.models_dir);
  // The sources by id.
  std::map<int, fs::path> sources;
  ModelsInfo source_info;
  if (bop) {
    source_info = ReadModelsInfo(
        (fs::path(options.models_dir) / "models_info.json").string());
    for (const auto& [obj_id, info] : source_info) {
      sources[obj_id] = fs::path(options.models_dir) / BopMeshName(obj_id);
    }
  } else {
    int obj_id = 1;
    for (const fs::path& file : MeshFiles(options.models_dir)) {
      sources[obj_id++] = file;
    }
  }
  if (sources.empty()) {
    throw Error(options.models_dir +
                ": holds no mesh file (PLY, OBJ, STL, glTF, ...)");
  }
  std::vector<int> obj_ids = options.obj_ids;
  if (obj_ids.empty()) {
    for (const auto& [obj_id, path] : sources) obj_ids.push_back(obj_id);
  }
  for (int obj_id : obj_ids) {
    if (!sources.count(obj_id)) {
      throw Error(options.models_dir + ": has no object " +
                  std::to_string(obj_id) + " (it has " +
                  std::to_string(sources.size()) + " meshes)");
    }
  }

  const fs::path models = fs::path(root) / "models";
  const fs::path models_eval = fs::path(root) / "models_eval";
  std::vector<ImportedObject> imported;
  ModelsInfo info_out;
  for (int obj_id : obj_ids) {
    const std::string path = sources.at(obj_id).string();
    ImportedObject object;
    object.source = path;
    Mesh mesh;
    if (bop) {
      mesh = ReadMesh(path);
      object.color_source = mesh.colors.empty() ? "none" : "vertex colours";
      if (MeshDiameterMm(mesh) <= 0.0) {
        throw Error(path + ": all vertices of the mesh are at one point");
      }
    } else {
      ImportedMesh imported_mesh = ImportMesh(path, options.unit);
      mesh = std::move(imported_mesh.mesh);
      object.color_source = imported_mesh.color_source;
    }
    // A BOP folder's diameter and symmetries are BOP's own definitions.
    const ModelInfo info =
        bop ? source_info.at(obj_id) : ModelInfoFromMesh(mesh);
    object.object.obj_id = obj_id;
    object.object.name = bop ? BopMeshName(obj_id).substr(0, 10)
                             : sources.at(obj_id).stem().string();
    object.object.diameter_mm = info.diameter_mm;
    object.triangles = mesh.num_triangles();
    object.symmetric = info.IsSymmetric();
    object.warning = UnitWarning(path, info.diameter_mm);
    const Mesh render_mesh = Decimate(mesh, options.max_render_triangles);
    object.render_triangles = render_mesh.num_triangles();
    WritePly((models / BopMeshName(obj_id)).string(), render_mesh);
    WritePly((models_eval / BopMeshName(obj_id)).string(), mesh);
    info_out[obj_id] = info;
    imported.push_back(object);
  }
  WriteModelsInfo((models_eval / "models_info.json").string(), info_out);
  WriteModelsInfo((models / "models_info.json").string(), info_out);
  return imported;
}

}  // namespace posesynth

#include "posesynth/io/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <meshoptimizer.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// Area-weighted vertex normals: n_v = normalise(sum over the triangles t at v
// of (b - a) x (c - a)), the cross product being twice the area times the
// unit face normal. A vertex in no non-degenerate triangle gets (0, 0, 0).
std::vector<Eigen::Vector3f> ComputeVertexNormals(const Mesh& mesh) {
  std::vector<Eigen::Vector3f> normals(mesh.vertices_mm.size(),
                                       Eigen::Vector3f::Zero());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices_mm[t[0]];
    const Eigen::Vector3f face_normal =
        (mesh.vertices_mm[t[1]] - a).cross(mesh.vertices_mm[t[2]] - a);
    for (int k = 0; k < 3; ++k) normals[t[k]] += face_normal;
  }
  for (Eigen::Vector3f& n : normals) {
    const float norm = n.norm();
    if (norm > 0.0f) n /= norm;
  }
  return normals;
}

}  // namespace

Mesh ReadMesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw Error(path + ": mesh file missing");
  }
  Assimp::Importer importer;
  // No aiProcess_JoinIdenticalVertices and no post-processing that splits
  // or sorts meshes: the vertex list of a PLY stays the file's own.
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    throw Error(path + ": unreadable mesh (" +
                std::string(importer.GetErrorString()) + ")");
  }
  Mesh mesh;
  bool all_have_normals = scene->mNumMeshes > 0;
  bool all_have_colors = scene->mNumMeshes > 0;
  for (unsigned int m = 0; m < scene->mNumMeshes; ++m) {
    all_have_normals = all_have_normals && scene->mMeshes[m]->HasNormals();
    all_have_colors = all_have_colors && scene->mMeshes[m]->HasVertexColors(0);
  }
  for (unsigned int m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices_mm.size());
    for (unsigned int v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh.vertices_mm.emplace_back(p.x, p.y, p.z);
      if (all_have_normals) {
        const aiVector3D& n = part->mNormals[v];
        mesh.normals.emplace_back(n.x, n.y, n.z);
      }
      if (all_have_colors) {
        const aiColor4D& c = part->mColors[0][v];
        mesh.colors.emplace_back(c.r, c.g, c.b);
      }
    }
    for (unsigned int f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                  offset + static_cast<int>(face.mIndices[1]),
                                  offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) {
    throw Error(path + ": mesh has no triangles");
  }
  for (const Eigen::Vector3f& v : mesh.vertices_mm) {
    if (!v.allFinite()) throw Error(path + ": mesh has non-finite vertices");
  }
  if (mesh.normals.empty()) mesh.normals = ComputeVertexNormals(mesh);
  return mesh;
}

Mesh Decimate(const Mesh& mesh, int max_triangles) {
  if (max_triangles < 1) {
    throw Error("Decimate: max_triangles must be positive, got " +
                std::to_string(max_triangles));
  }
  if (mesh.num_triangles() <= max_triangles) return mesh;

  std::vector<unsigned int> indices;
  indices.reserve(mesh.triangles.size() * 3);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k)
      indices.push_back(static_cast<unsigned int>(t[k]));
  }
  std::vector<float> positions;
  positions.reserve(mesh.vertices_mm.size() * 3);
  for (const Eigen::Vector3f& v : mesh.vertices_mm) {
    positions.insert(positions.end(), {v.x(), v.y(), v.z()});
  }
  const size_t target_index_count = static_cast<size_t>(max_triangles) * 3;
  // Edge collapses ordered by quadric error; a target_error of 1 (relative to
  // the mesh extent) lets the simplifier go as far as the topology allows.
  std::vector<unsigned int> simplified(indices.size());
  size_t count = meshopt_simplify(
      simplified.data(), indices.data(), indices.size(), positions.data(),
      mesh.vertices_mm.size(), sizeof(float) * 3, target_index_count, 1.0f);
  if (count > target_index_count) {
    // Locked borders or non-manifold parts can stop edge collapses short of
    // the target; vertex clustering then reaches it.
    count = meshopt_simplifySloppy(
        simplified.data(), indices.data(), indices.size(), positions.data(),
        mesh.vertices_mm.size(), sizeof(float) * 3, target_index_count, 1.0f);
  }
  simplified.resize(count);

  // Compact: kept vertices keep their relative order and attributes.
  std::vector<int> remap(mesh.vertices_mm.size(), -1);
  for (unsigned int index : simplified) remap[index] = 0;
  Mesh result;
  for (size_t v = 0; v < remap.size(); ++v) {
    if (remap[v] < 0) continue;
    remap[v] = static_cast<int>(result.vertices_mm.size());
    result.vertices_mm.push_back(mesh.vertices_mm[v]);
    if (!mesh.normals.empty()) result.normals.push_back(mesh.normals[v]);
    if (!mesh.colors.empty()) result.colors.push_back(mesh.colors[v]);
  }
  for (size_t i = 0; i + 2 < simplified.size(); i += 3) {
    result.triangles.emplace_back(remap[simplified[i]],
                                  remap[simplified[i + 1]],
                                  remap[simplified[i + 2]]);
  }
  return result;
}

}  // namespace posesynth

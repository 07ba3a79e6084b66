#include "posesynth/io/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <meshoptimizer.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

// n_v = normalise(sum over the triangles t at v of (b - a) x (c - a)), the
// cross product being twice the area times the unit face normal.
std::vector<Eigen::Vector3f> VertexNormals(const Mesh& mesh) {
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

namespace {

// The element counts of a PLY header. assimp 5.2 loops forever on a header
// without end_header, so the header is checked here first; the declared
// vertex count also tells whether the vertex list was read whole.
struct PlyHeader {
  bool is_ply = false;
  long num_vertices = -1;
};

PlyHeader ReadPlyHeader(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": mesh file cannot be opened");
  std::string line;
  PlyHeader header;
  std::getline(file, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "ply") return header;  // another format
  header.is_ply = true;
  constexpr int kMaxHeaderLines = 10000;
  for (int i = 0; i < kMaxHeaderLines && std::getline(file, line); ++i) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") return header;
    std::istringstream words(line);
    std::string keyword, name, count;
    words >> keyword >> name >> count;
    if (keyword != "element") continue;
    size_t end = 0;
    long value = -1;
    try {
      value = std::stol(count, &end);
    } catch (const std::exception&) {
      end = 0;
    }
    if (end == 0 || end != count.size() || value < 0) {
      throw Error(path + ": PLY header: element '" + name + "' has count '" +
                  count + "', expected a non-negative integer");
    }
    if (name == "vertex") header.num_vertices = value;
  }
  throw Error(path + ": PLY header has no end_header line");
}

}  // namespace

Mesh ReadMesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw Error(path + ": mesh file missing");
  }
  const PlyHeader ply_header = ReadPlyHeader(path);
  Assimp::Importer importer;
  // No post-processing that splits, sorts or merges: a PLY's vertex list
  // stays the file's own (assimp's PLY reader shares vertices between
  // faces). assimp's OBJ reader instead makes one vertex per face corner;
  // joining identical corners restores the file's vertices (split only where
  // a corner's normal or texture coordinate differs), in order of first use.
  // Polygons are triangulated below, not by aiProcess_Triangulate: assimp
  // 5.2's triangulation aborts the process (ai_assert) on some malformed
  // face lists (fuzz/regressions/mesh/).
  unsigned int flags = aiProcess_ValidateDataStructure;
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (extension == ".obj") flags |= aiProcess_JoinIdenticalVertices;
  const aiScene* scene = importer.ReadFile(path, flags);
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
    // A polygon (v0, ..., vn-1) becomes the fan (v0, vi, vi+1); points and
    // lines (fewer than 3 indices) are skipped.
    for (unsigned int f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      for (unsigned int i = 0; i < face.mNumIndices; ++i) {
        if (face.mIndices[i] >= part->mNumVertices) {
          throw Error(path + ": face " + std::to_string(f) +
                      " indexes vertex " + std::to_string(face.mIndices[i]) +
                      " of " + std::to_string(part->mNumVertices));
        }
      }
      for (unsigned int i = 1; i + 1 < face.mNumIndices; ++i) {
        mesh.triangles.emplace_back(
            offset + static_cast<int>(face.mIndices[0]),
            offset + static_cast<int>(face.mIndices[i]),
            offset + static_cast<int>(face.mIndices[i + 1]));
      }
    }
  }
  if (ply_header.is_ply &&
      static_cast<long>(mesh.vertices_mm.size()) != ply_header.num_vertices) {
    throw Error(path + ": read " + std::to_string(mesh.vertices_mm.size()) +
                " vertices, the PLY header declares " +
                std::to_string(ply_header.num_vertices) + " (truncated file?)");
  }
  if (mesh.triangles.empty()) {
    throw Error(path + ": mesh has no triangles");
  }
  for (const Eigen::Vector3f& v : mesh.vertices_mm) {
    if (!v.allFinite()) throw Error(path + ": mesh has non-finite vertices");
  }
  if (mesh.normals.empty()) mesh.normals = VertexNormals(mesh);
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

#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace posesynth {

// A triangle mesh in the object's frame, in millimetres (BOP models).
// normals and colors are per vertex and either empty or of vertices' size;
// colors are RGB in [0, 1].
struct Mesh {
  std::vector<Eigen::Vector3f> vertices_mm;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector3f> colors;
  std::vector<Eigen::Vector3i> triangles;

  int num_triangles() const { return static_cast<int>(triangles.size()); }
};

// Reads a PLY (binary or ASCII, with vertex colours and normals) or OBJ
// through assimp, without merging or reordering vertices. Throws
// posesynth::Error naming the file if it is missing, unreadable or has no
// triangles. Normals are computed when the file has none.
Mesh ReadMesh(const std::string& path);

// A copy simplified to at most max_triangles (meshoptimizer's
// edge-collapse simplifier, keeping colours and normals of kept vertices);
// the mesh itself when it is small enough.
Mesh Decimate(const Mesh& mesh, int max_triangles);

}  // namespace posesynth

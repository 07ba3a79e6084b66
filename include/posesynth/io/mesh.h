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
// through assimp, without merging or reordering vertices: a PLY gives its
// vertex list as in the file (checked against the header's count), polygons
// triangulated. assimp splits an OBJ's vertices per face corner; identical
// corners are joined again, giving the file's referenced vertices in order of
// first use. Coordinates are kept as in the file (BOP models are in mm);
// uchar colours are scaled to [0, 1]. Normals, when the file has none, are
// the area-weighted means of the adjacent face normals (zero on a vertex
// of no face). Throws posesynth::Error naming the file if it is missing,
// unreadable, truncated or has no triangles.
Mesh ReadMesh(const std::string& path);

// Area-weighted vertex normals of the mesh's triangles; (0, 0, 0) for a
// vertex of no non-degenerate triangle.
std::vector<Eigen::Vector3f> VertexNormals(const Mesh& mesh);

// A copy simplified to at most max_triangles (meshoptimizer's
// edge-collapse simplifier, or its vertex clustering when collapses stop
// short of the target); kept vertices keep their order, colours and normals,
// unused ones are dropped. The mesh itself when it is small enough. Throws
// posesynth::Error when max_triangles < 1.
Mesh Decimate(const Mesh& mesh, int max_triangles);

}  // namespace posesynth

#include "posesynth/io/ply_writer.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

template <typename T>
void Append(std::string* bytes, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  bytes->append(raw, sizeof(T));
}

uint8_t ColorByte(float channel) {
  const float clamped = std::min(1.0f, std::max(0.0f, channel));
  return static_cast<uint8_t>(std::lround(255.0f * clamped));
}

}  // namespace

void WritePly(const std::string& path, const Mesh& mesh) {
  const size_t n = mesh.vertices_mm.size();
  if (!mesh.normals.empty() && mesh.normals.size() != n) {
    throw Error(path + ": " + std::to_string(mesh.normals.size()) +
                " normals for " + std::to_string(n) + " vertices");
  }
  if (!mesh.colors.empty() && mesh.colors.size() != n) {
    throw Error(path + ": " + std::to_string(mesh.colors.size()) +
                " colours for " + std::to_string(n) + " vertices");
  }
  const bool colored = !mesh.colors.empty();
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\ncomment written by posesynth\n"
      "element vertex " +
      std::to_string(n) +
      "\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n";
  if (colored) {
    bytes += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  }
  bytes += "element face " + std::to_string(mesh.triangles.size()) +
           "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t v = 0; v < n; ++v) {
    const Eigen::Vector3f normal =
        mesh.normals.empty() ? Eigen::Vector3f::Zero() : mesh.normals[v];
    for (int k = 0; k < 3; ++k) Append<float>(&bytes, mesh.vertices_mm[v][k]);
    for (int k = 0; k < 3; ++k) Append<float>(&bytes, normal[k]);
    if (colored) {
      for (int k = 0; k < 3; ++k)
        Append<uint8_t>(&bytes, ColorByte(mesh.colors[v][k]));
    }
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    Append<uint8_t>(&bytes, 3);
    for (int k = 0; k < 3; ++k) Append<int32_t>(&bytes, t[k]);
  }
  WriteFileAtomically(path, bytes);
}

}  // namespace posesynth

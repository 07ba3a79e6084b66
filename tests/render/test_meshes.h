#pragma once

#include <Eigen/Core>
#include <cmath>

#include "posesynth/io/mesh.h"

namespace posesynth {

// A UV sphere of `radius_mm` around `centre_mm` (object frame), with outward
// normals and colours that vary over the surface.
inline Mesh SphereMesh(const Eigen::Vector3f& centre_mm, float radius_mm,
                       int rings, int segments) {
  Mesh mesh;
  for (int i = 0; i <= rings; ++i) {
    const float theta = static_cast<float>(M_PI) * i / rings;
    for (int j = 0; j <= segments; ++j) {
      const float phi = 2.0f * static_cast<float>(M_PI) * j / segments;
      const Eigen::Vector3f n(std::sin(theta) * std::cos(phi),
                              std::sin(theta) * std::sin(phi), std::cos(theta));
      mesh.vertices_mm.push_back(centre_mm + radius_mm * n);
      mesh.normals.push_back(n);
      mesh.colors.push_back(0.5f * (n + Eigen::Vector3f::Ones()));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const int a = i * (segments + 1) + j;
      const int b = a + segments + 1;
      mesh.triangles.emplace_back(a, b, a + 1);
      mesh.triangles.emplace_back(a + 1, b, b + 1);
    }
  }
  return mesh;
}

// An axis-aligned rectangle [x0, x1] x [y0, y1] at z = z_mm (object frame),
// one colour, normals along `normal_z` * z.
inline Mesh PlateMesh(float x0, float y0, float x1, float y1, float z_mm,
                      const Eigen::Vector3f& color, float normal_z = -1.0f) {
  Mesh mesh;
  mesh.vertices_mm = {
      {x0, y0, z_mm}, {x1, y0, z_mm}, {x1, y1, z_mm}, {x0, y1, z_mm}};
  mesh.normals.assign(4, Eigen::Vector3f(0, 0, normal_z));
  mesh.colors.assign(4, color);
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

}  // namespace posesynth

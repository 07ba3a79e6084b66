// MeshDiameterMm equals the largest pairwise distance found by brute force,
// on a cube (closed form) and on random clouds, elongated and round (the
// round one prunes least).

#include "posesynth/io/model_info_from_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace posesynth {
namespace {

double BruteForceDiameter(const Mesh& mesh) {
  double best = 0.0;
  for (size_t i = 0; i < mesh.vertices_mm.size(); ++i) {
    for (size_t j = i + 1; j < mesh.vertices_mm.size(); ++j) {
      best = std::max<double>(
          best, (mesh.vertices_mm[i] - mesh.vertices_mm[j]).norm());
    }
  }
  return best;
}

TEST(MeshDiameterTest, CubeDiagonal) {
  Mesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices_mm.emplace_back(i & 1 ? 10 : -10, i & 2 ? 10 : -10,
                                  i & 4 ? 10 : -10);
  }
  EXPECT_NEAR(MeshDiameterMm(mesh), 20.0 * std::sqrt(3.0), 1e-5);
  const ModelInfo info = ModelInfoFromMesh(mesh);
  EXPECT_NEAR(info.min_mm.x(), -10.0, 1e-9);
  EXPECT_NEAR(info.size_mm.z(), 20.0, 1e-9);
  EXPECT_FALSE(info.IsSymmetric());
}

TEST(MeshDiameterTest, EqualsBruteForceOnRandomClouds) {
  std::mt19937 rng(7);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (const Eigen::Vector3f& scale :
       {Eigen::Vector3f(100, 20, 5), Eigen::Vector3f(30, 30, 30)}) {
    for (int trial = 0; trial < 5; ++trial) {
      Mesh mesh;
      for (int i = 0; i < 400; ++i) {
        Eigen::Vector3f p(normal(rng), normal(rng), normal(rng));
        if (scale.x() == scale.y()) p.normalize();  // on a sphere
        mesh.vertices_mm.push_back(p.cwiseProduct(scale));
      }
      EXPECT_NEAR(MeshDiameterMm(mesh), BruteForceDiameter(mesh), 1e-4);
    }
  }
}

TEST(MeshDiameterTest, DegenerateMeshes) {
  Mesh mesh;
  EXPECT_EQ(MeshDiameterMm(mesh), 0.0);
  mesh.vertices_mm.assign(3, Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(MeshDiameterMm(mesh), 0.0);
}

}  // namespace
}  // namespace posesynth

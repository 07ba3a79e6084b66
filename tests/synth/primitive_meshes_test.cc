#include "posesynth/synth/primitive_meshes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// Every triangle winds counter-clockwise seen from outside: its geometric
// normal agrees with its vertex normals and points away from the centre.
void ExpectOutwardClosedSurface(const Mesh& mesh) {
  ASSERT_EQ(mesh.normals.size(), mesh.vertices_mm.size());
  ASSERT_EQ(mesh.colors.size(), mesh.vertices_mm.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f a = mesh.vertices_mm[t[0]];
    const Eigen::Vector3f b = mesh.vertices_mm[t[1]];
    const Eigen::Vector3f c = mesh.vertices_mm[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    ASSERT_GT(n.norm(), 0.0f);
    EXPECT_GT(n.dot(mesh.normals[t[0]]), 0.0f);
    EXPECT_GT(n.dot((a + b + c) / 3.0f), 0.0f);
  }
  for (const Eigen::Vector3f& color : mesh.colors) {
    EXPECT_TRUE((color.array() >= 0).all() && (color.array() <= 1).all());
  }
}

TEST(PrimitiveMeshes, BoxHasItsSizeAndOutwardFaces) {
  Rng rng(1);
  const Mesh box =
      MakeBox(Eigen::Vector3f(30, 50, 70), Eigen::Vector3f(0.2, 0.4, 0.6), rng);
  Eigen::Vector3f lo = box.vertices_mm[0], hi = box.vertices_mm[0];
  for (const Eigen::Vector3f& v : box.vertices_mm) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_LT((hi - lo - Eigen::Vector3f(30, 50, 70)).norm(), 1e-4);
  EXPECT_LT((hi + lo).norm(), 1e-4);
  ExpectOutwardClosedSurface(box);
}

TEST(PrimitiveMeshes, CylinderHasOutwardFaces) {
  Rng rng(2);
  ExpectOutwardClosedSurface(
      MakeCylinder(20, 60, Eigen::Vector3f(0.8, 0.1, 0.1), rng));
  EXPECT_THROW(MakeCylinder(-1, 60, Eigen::Vector3f(0, 0, 0), rng), Error);
}

TEST(PrimitiveMeshes, TexturedPlaneIsNotOneColour) {
  Rng rng(3);
  for (int i = 0; i < 5; ++i) {
    const Mesh plane = MakeTexturedPlane(1000, 32, rng);
    EXPECT_EQ(plane.vertices_mm.size(), 33u * 33u);
    EXPECT_EQ(plane.triangles.size(), 2u * 32u * 32u);
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (const Eigen::Vector3f& c : plane.colors) mean += c;
    mean /= static_cast<float>(plane.colors.size());
    double variance = 0.0;
    for (const Eigen::Vector3f& c : plane.colors) {
      variance += (c - mean).squaredNorm();
    }
    variance /= plane.colors.size();
    // Two random colours mixed by a pattern: colours vary across the plane
    // (unless the two colours happen to coincide, which these seeds avoid).
    EXPECT_GT(std::sqrt(variance), 0.02) << i;
  }
}

}  // namespace
}  // namespace posesynth

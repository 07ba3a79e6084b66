#include "posesynth/synth/resting_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "posesynth/core/random_rotation.h"
#include "posesynth/io/mesh.h"
#include "posesynth/synth/primitive_meshes.h"

namespace posesynth {
namespace {

Mesh Shifted(Mesh mesh, const Eigen::Vector3f& offset) {
  for (Eigen::Vector3f& v : mesh.vertices_mm) v += offset;
  return mesh;
}

TEST(CenterOfMass, IsTheCentreOfABoxAndACylinder) {
  Rng rng(1);
  const Eigen::Vector3f offset(12, -7, 30);
  const Mesh box = Shifted(
      MakeBox(Eigen::Vector3f(40, 60, 90), Eigen::Vector3f(1, 0, 0), rng),
      offset);
  EXPECT_LT((CenterOfMass(box) - offset.cast<double>()).norm(), 1e-6);
  const Mesh cylinder =
      Shifted(MakeCylinder(25, 80, Eigen::Vector3f(0, 1, 0), rng), offset);
  EXPECT_LT((CenterOfMass(cylinder) - offset.cast<double>()).norm(), 1e-4);
}

// The support polygon (hull of the lowest vertices) holds the projection of
// the centre of mass, and resting again changes nothing.
void ExpectStable(const Mesh& mesh, const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d com = rotation * CenterOfMass(mesh);
  double z_min = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& v : mesh.vertices_mm) {
    z_min = std::min(z_min, (rotation * v.cast<double>()).z());
  }
  std::vector<cv::Point2f> contacts, hull;
  for (const Eigen::Vector3f& v : mesh.vertices_mm) {
    const Eigen::Vector3d w = rotation * v.cast<double>();
    if (w.z() < z_min + 0.5) contacts.emplace_back(w.x(), w.y());
  }
  cv::convexHull(contacts, hull);
  ASSERT_GE(hull.size(), 3u);
  EXPECT_GT(cv::pointPolygonTest(hull, cv::Point2f(com.x(), com.y()), false),
            0);
  EXPECT_LT(com.z() - z_min, std::numeric_limits<double>::infinity());
  const Eigen::Matrix3d again =
      RestingRotation(mesh, CenterOfMass(mesh), rotation);
  EXPECT_LT((again - rotation).norm(), 1e-9);
}

TEST(RestingRotation, PutsABoxOnOneOfItsFaces) {
  Rng rng(2);
  const Mesh box =
      MakeBox(Eigen::Vector3f(40, 70, 120), Eigen::Vector3f(1, 1, 0), rng);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d r =
        RestingRotation(box, CenterOfMass(box), RandomRotation(rng));
    // Some box axis points straight down or up.
    const Eigen::Vector3d down = r.transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(down.cwiseAbs().maxCoeff(), 1.0, 1e-9);
    ExpectStable(box, r);
  }
}

TEST(RestingRotation, RestsARealModelStably) {
  const Mesh mesh =
      ReadMesh(POSESYNTH_SOURCE_DIR "/data/lmo/models/obj_000001.ply");
  Rng rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    ExpectStable(
        mesh, RestingRotation(mesh, CenterOfMass(mesh), RandomRotation(rng)));
  }
}

TEST(RestingRotation, LowersTheCentreOfMass) {
  Rng rng(4);
  const Mesh cylinder = MakeCylinder(20, 150, Eigen::Vector3f(0, 0, 1), rng);
  const Eigen::Vector3d com = CenterOfMass(cylinder);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d start = RandomRotation(rng);
    auto height = [&](const Eigen::Matrix3d& r) {
      double z_min = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3f& v : cylinder.vertices_mm) {
        z_min = std::min(z_min, (r * v.cast<double>()).z());
      }
      return (r * com).z() - z_min;
    };
    const Eigen::Matrix3d rest = RestingRotation(cylinder, com, start);
    EXPECT_LE(height(rest), height(start) + 1e-9);
    // A long thin cylinder lies on its side (axis horizontal) or stands.
    const double axis_z = std::abs((rest * Eigen::Vector3d::UnitZ()).z());
    EXPECT_TRUE(axis_z < 1e-6 || axis_z > 1 - 1e-6) << axis_z;
  }
}

}  // namespace
}  // namespace posesynth

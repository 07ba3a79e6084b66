#include "posesynth/synth/stand_in_depth.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "posesynth/core/error.h"
#include "posesynth/synth/dataset_generator.h"
#include "posesynth/synth/primitive_meshes.h"

namespace posesynth {
namespace {

// The corners of a box of the given size standing on the z = 0 plane of
// `table` (table to camera) at (x, y): its bottom face on the plane.
Eigen::Matrix3Xd BoxOnTable(const Pose& table, double x_mm, double y_mm,
                            const Eigen::Vector3d& size_mm) {
  Eigen::Matrix3Xd corners(3, 8);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d local(x_mm + ((i & 1) ? 0.5 : -0.5) * size_mm.x(),
                                y_mm + ((i & 2) ? 0.5 : -0.5) * size_mm.y(),
                                (i & 4) ? size_mm.z() : 0.0);
    corners.col(i) = table * local;
  }
  return corners;
}

// A table 1 m in front of the camera, seen from 35 degrees above it: its
// z axis (up) points towards the camera's side.
Pose TiltedTable() {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(M_PI - 35.0 * M_PI / 180.0, Eigen::Vector3d::UnitX())
          .toRotationMatrix() *
      Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return Pose(rotation, Eigen::Vector3d(30.0, 80.0, 1000.0));
}

// Objects of very different heights: the plane through their centres is
// tilted against the table, so the fit must go through their lowest points.
TEST(FitSupportPlane, FindsTheTableUnderObjectsOfDifferentHeights) {
  const Pose table = TiltedTable();
  const std::vector<Eigen::Matrix3Xd> objects = {
      BoxOnTable(table, -150.0, -100.0, {60, 60, 40}),
      BoxOnTable(table, 120.0, -80.0, {50, 80, 250}),
      BoxOnTable(table, 0.0, 140.0, {90, 40, 120}),
      BoxOnTable(table, -60.0, 60.0, {30, 30, 20})};
  const SupportPlane plane = FitSupportPlane(objects);
  const Eigen::Vector3d up = table.rotation().col(2);
  EXPECT_NEAR(plane.normal.dot(up), 1.0, 1e-9) << plane.normal.transpose();
  EXPECT_NEAR(plane.offset_mm, up.dot(table.translation_mm()), 1e-6);
  EXPECT_NEAR(plane.normal.dot(plane.center_mm), plane.offset_mm, 1e-6);
  // The camera (the origin) is on the side the normal points to.
  EXPECT_GT(0.0, plane.offset_mm);
}

TEST(FitSupportPlane, TurnsTheNormalToTheCameraWhateverTheTablesSide) {
  // The same table upside down (its z axis away from the camera).
  const Pose table = TiltedTable();
  const Pose flipped(
      table.rotation() *
          Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
      table.translation_mm());
  std::vector<Eigen::Matrix3Xd> objects;
  for (double x : {-100.0, 0.0, 100.0}) {
    Eigen::Matrix3Xd point(3, 1);
    point.col(0) = flipped * Eigen::Vector3d(x, x * x / 100.0, 0.0);
    objects.push_back(point);
  }
  const SupportPlane plane = FitSupportPlane(objects);
  EXPECT_NEAR(plane.normal.dot(table.rotation().col(2)), 1.0, 1e-9);
}

TEST(FitSupportPlane, RefusesWhatDefinesNoPlane) {
  const Pose table = TiltedTable();
  const Eigen::Matrix3Xd box = BoxOnTable(table, 0.0, 0.0, {50, 50, 50});
  EXPECT_THROW(FitSupportPlane({box, box}), Error);
  // Three objects in a row: their lowest points are collinear.
  std::vector<Eigen::Matrix3Xd> row;
  for (double x : {-100.0, 0.0, 100.0}) {
    Eigen::Matrix3Xd point(3, 1);
    point.col(0) = table * Eigen::Vector3d(x, 0.0, 0.0);
    row.push_back(point);
  }
  EXPECT_THROW(FitSupportPlane(row), Error);
  EXPECT_THROW(FitSupportPlane({box, box, Eigen::Matrix3Xd(3, 0)}), Error);
  Eigen::Matrix3Xd not_finite = box;
  not_finite(1, 3) = NAN;
  EXPECT_THROW(FitSupportPlane({box, box, not_finite}), Error);
}

TEST(SupportPlanePose, CarriesThePlanesFrameOntoTheSupportPlane) {
  for (const Eigen::Vector3d& normal :
       {Eigen::Vector3d(0.1, -0.6, -0.79), Eigen::Vector3d(-0.99, 0.1, 0.0)}) {
    SupportPlane plane;
    plane.normal = normal.normalized();
    plane.center_mm = Eigen::Vector3d(10.0, -20.0, 900.0);
    plane.offset_mm = plane.normal.dot(plane.center_mm);
    const Pose pose = SupportPlanePose(plane);
    const Eigen::Matrix3d& r = pose.rotation();
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0,
                1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    EXPECT_NEAR((r.col(2) - plane.normal).norm(), 0.0, 1e-12);
    EXPECT_NEAR((pose.translation_mm() - plane.center_mm).norm(), 0.0, 1e-12);
  }
}

TEST(BackWallPose, StandsOnThePlaneBehindTheObjectsFacingTheCamera) {
  const Pose table = TiltedTable();
  SupportPlane plane;
  plane.normal = table.rotation().col(2);
  plane.center_mm = table.translation_mm();
  plane.offset_mm = plane.normal.dot(plane.center_mm);
  const std::optional<Pose> wall = BackWallPose(plane, 1500.0, 4000.0);
  ASSERT_TRUE(wall.has_value());
  const Eigen::Matrix3d& r = wall->rotation();
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0,
              1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  const Eigen::Vector3d facing = r.col(2);
  EXPECT_NEAR(facing.dot(plane.normal), 0.0, 1e-12);
  // The camera is in front of the wall, the objects' centre 1500 mm in
  // front of it along its normal.
  EXPECT_GT(facing.dot(-wall->translation_mm()), 0.0);
  EXPECT_NEAR(facing.dot(plane.center_mm - wall->translation_mm()), 1500.0,
              1e-9);
  // The wall's centre is half its side above the plane: its lower edge on it.
  EXPECT_NEAR(plane.normal.dot(wall->translation_mm()) - plane.offset_mm,
              2000.0, 1e-9);
  // A camera straight above the plane's centre has no wall behind.
  SupportPlane below;
  below.center_mm = Eigen::Vector3d(0, 0, 1000);
  below.offset_mm = -1000.0;
  EXPECT_FALSE(BackWallPose(below, 1500.0, 4000.0).has_value());
}

// A box on a plane seen by the Kinect model: where the plane is seen, the
// stand-in depth is the plane's within the sensor's noise; on the box it is
// nearer by the box's height; the projector's shadow beside the box has no
// depth.
TEST(RenderStandInDepth, MeasuresThePlaneAndTheObjectOnIt) {
  const Camera camera = KinectCamera(160, 120);
  Renderer renderer(camera.width(), camera.height());
  Rng rng(3);
  const int plane_mesh = renderer.AddMesh(MakeTexturedPlane(4000.0f, 4, rng));
  const int box_mesh =
      renderer.AddMesh(MakeBox({200, 200, 300}, {1, 0, 0}, rng));
  // Plane z = 1200 mm facing the camera; box centre 150 mm in front of it.
  SupportPlane plane;
  plane.normal = Eigen::Vector3d(0, 0, -1);
  plane.center_mm = Eigen::Vector3d(0, 0, 1200);
  plane.offset_mm = -1200.0;
  const Pose box_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1050));
  KinectNoiseConfig config;
  config.dropout_probability = 0.0;
  const KinectNoiseModel kinect(config);
  const StandInRender stand_in = RenderStandInDepth(
      renderer, camera,
      {{plane_mesh, SupportPlanePose(plane), 1}, {box_mesh, box_pose, 2}},
      kinect, rng);
  const cv::Mat& depth = stand_in.depth_mm;
  // The labels are the camera's render: the box in the middle, the plane
  // around it.
  EXPECT_EQ(stand_in.label.at<uint16_t>(60, 80), 2);
  EXPECT_EQ(stand_in.label.at<uint16_t>(60, 150), 1);
  ASSERT_EQ(depth.type(), CV_32FC1);
  ASSERT_EQ(depth.size(), cv::Size(160, 120));
  const double plane_tolerance_mm =
      4.0 * kinect.AxialSigmaMm(1200.0) + kinect.DisparityStepMm(1200.0);
  const double box_tolerance_mm =
      4.0 * kinect.AxialSigmaMm(900.0) + kinect.DisparityStepMm(900.0);
  // (The projector, 75 mm to the right, does not see the image's leftmost
  // columns of the plane.)
  EXPECT_NEAR(depth.at<float>(60, 20), 1200.0, plane_tolerance_mm);
  EXPECT_NEAR(depth.at<float>(60, 150), 1200.0, plane_tolerance_mm);
  EXPECT_NEAR(depth.at<float>(60, 80), 900.0, box_tolerance_mm);
  // The projector sits 75 mm along +x: the box's front edge at x = -100 mm,
  // z = 900 mm hides the plane from it over x in [75 - 175 * 1200 / 900,
  // -100] mm; the camera sees the part left of the edge's projection.
  const double edge_px = camera.cx() + camera.fx() * -100.0 / 900.0;
  const double shadow_end_px =
      camera.cx() + camera.fx() * (75.0 - 175.0 * 1200.0 / 900.0) / 1200.0;
  const int shadow_col =
      static_cast<int>(std::floor(0.5 * (edge_px + shadow_end_px)));
  EXPECT_EQ(depth.at<float>(60, shadow_col), 0.0f) << shadow_col;
}

}  // namespace
}  // namespace posesynth

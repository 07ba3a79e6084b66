#include "posesynth/render/window_rasterizer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "posesynth/core/error.h"
#include "posesynth/core/rng.h"
#include "posesynth/io/mesh.h"
#include "posesynth/render/renderer.h"
#include "test_meshes.h"

namespace posesynth {
namespace {

Camera LmoCamera() {
  return Camera(572.4114, 573.57043, 325.2611, 242.04899, 640, 480);
}

// The square window of side `side_px` image pixels centred on the
// projection of t, rendered at `output_px` a side.
RenderWindow WindowAround(const Camera& camera, const Eigen::Vector3d& t_mm,
                          double side_px, int output_px) {
  const Eigen::Vector2d centre = camera.Project(t_mm);
  RenderWindow window;
  window.x0 = centre.x() - side_px / 2;
  window.y0 = centre.y() - side_px / 2;
  window.width = window.height = side_px;
  window.output_width = window.output_height = output_px;
  return window;
}

struct Agreement {
  int union_px = 0;
  int label_mismatch_px = 0;
  std::vector<double> depth_error_mm;  // where both are labelled
  std::vector<double> coordinate_error_mm;
};

Agreement Compare(const RenderOutput& a, const RenderOutput& b) {
  Agreement agreement;
  for (int row = 0; row < a.label.rows; ++row) {
    for (int col = 0; col < a.label.cols; ++col) {
      const bool in_a = a.label.at<uint16_t>(row, col) != 0;
      const bool in_b = b.label.at<uint16_t>(row, col) != 0;
      if (!in_a && !in_b) continue;
      ++agreement.union_px;
      if (in_a != in_b) {
        ++agreement.label_mismatch_px;
        continue;
      }
      agreement.depth_error_mm.push_back(std::abs(
          a.depth_mm.at<float>(row, col) - b.depth_mm.at<float>(row, col)));
      agreement.coordinate_error_mm.push_back(
          cv::norm(a.object_coordinates_mm.at<cv::Vec3f>(row, col) -
                   b.object_coordinates_mm.at<cv::Vec3f>(row, col)));
    }
  }
  return agreement;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[static_cast<size_t>(q * (values.size() - 1))];
}

// The rasteriser draws what OSMesa draws: on a real LM-O scan (the can,
// decimated as the energies decimate it) at random poses and windows, the
// masks differ at no more than a few silhouette pixels and depth and
// coordinates agree to float precision away from depth edges.
TEST(WindowRasterizerTest, MatchesOsMesaOnARealScanAtRandomPoses) {
  const Mesh mesh = Decimate(
      ReadMesh(POSESYNTH_SOURCE_DIR "/data/lmo/models/obj_000005.ply"), 10000);
  const Camera camera = LmoCamera();
  Renderer renderer(200, 200);
  const int mesh_id = renderer.AddMesh(mesh);
  WindowRasterizer rasterizer(mesh);
  Rng rng(7);
  int union_px = 0, mismatch_px = 0;
  std::vector<double> depth_errors, coordinate_errors;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d axis(rng.Uniform(-1, 1), rng.Uniform(-1, 1),
                               rng.Uniform(-1, 1));
    const Eigen::Vector3d t(rng.Uniform(-150, 150), rng.Uniform(-100, 100),
                            rng.Uniform(500, 1500));
    const Pose pose(Eigen::AngleAxisd(rng.Uniform(0, M_PI), axis.normalized())
                        .toRotationMatrix(),
                    t);
    // The can's diameter is about 200 mm; some windows cut it off.
    const double side_px = 572.0 * rng.Uniform(120, 260) / t.z();
    const int output_px = trial % 2 == 0 ? 128 : 100;
    const RenderWindow window = WindowAround(camera, t, side_px, output_px);
    RenderObject object;
    object.mesh_id = mesh_id;
    object.pose = pose;
    const RenderOutput expected = renderer.RenderCrop(camera, {object}, window);
    const RenderOutput actual = rasterizer.Render(camera, pose, window);
    ASSERT_EQ(actual.label.size(), expected.label.size());
    ASSERT_EQ(actual.label.type(), CV_16UC1);
    ASSERT_EQ(actual.depth_mm.type(), CV_32FC1);
    ASSERT_EQ(actual.object_coordinates_mm.type(), CV_32FC3);
    const Agreement agreement = Compare(actual, expected);
    EXPECT_GT(agreement.union_px, 500) << "trial " << trial;
    union_px += agreement.union_px;
    mismatch_px += agreement.label_mismatch_px;
    depth_errors.insert(depth_errors.end(), agreement.depth_error_mm.begin(),
                        agreement.depth_error_mm.end());
    coordinate_errors.insert(coordinate_errors.end(),
                             agreement.coordinate_error_mm.begin(),
                             agreement.coordinate_error_mm.end());
  }
  EXPECT_LT(mismatch_px, 0.001 * union_px)
      << mismatch_px << " of " << union_px << " pixels differ in the mask";
  EXPECT_LT(Quantile(depth_errors, 0.5), 1e-3);
  EXPECT_LT(Quantile(depth_errors, 0.99), 0.01);
  EXPECT_LT(Quantile(coordinate_errors, 0.5), 1e-3);
  EXPECT_LT(Quantile(coordinate_errors, 0.99), 0.01);
}

// A plate facing the camera at 500 mm: the pixels whose centres lie inside
// its projection, no others, with its exact depth and coordinates.
TEST(WindowRasterizerTest, PlateCoversExactlyThePixelCentresInsideIt) {
  const Camera camera(500, 500, 50, 50, 100, 100);
  // x in [-20, 30] mm at 500 mm: image x in [30, 80]; y in [-10, 10]: [40, 60].
  const Mesh plate =
      PlateMesh(-20.3f, -10.1f, 30.2f, 10.4f, 0.0f, Eigen::Vector3f::Ones());
  WindowRasterizer rasterizer(plate);
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 500));
  RenderWindow window;
  window.width = window.height = 100;
  window.output_width = window.output_height = 100;
  const RenderOutput out = rasterizer.Render(camera, pose, window);
  for (int row = 0; row < 100; ++row) {
    for (int col = 0; col < 100; ++col) {
      const double x_mm = (col - 50) * 500.0 / 500.0;
      const double y_mm = (row - 50) * 500.0 / 500.0;
      const bool inside =
          x_mm > -20.3 && x_mm < 30.2 && y_mm > -10.1 && y_mm < 10.4;
      ASSERT_EQ(out.label.at<uint16_t>(row, col) != 0, inside)
          << "pixel " << col << ", " << row;
      if (!inside) {
        EXPECT_EQ(out.depth_mm.at<float>(row, col), 0.0f);
        continue;
      }
      EXPECT_NEAR(out.depth_mm.at<float>(row, col), 500.0, 1e-3);
      const cv::Vec3f y = out.object_coordinates_mm.at<cv::Vec3f>(row, col);
      EXPECT_NEAR(y[0], x_mm, 1e-3);
      EXPECT_NEAR(y[1], y_mm, 1e-3);
      EXPECT_NEAR(y[2], 0.0, 1e-3);
    }
  }
}

// The edge rule leaves no hole: a square split on a diagonal that passes
// through pixel centres covers every pixel.
TEST(WindowRasterizerTest, SharedEdgeThroughPixelCentresLeavesNoHole) {
  const Camera camera(100, 100, 0, 0, 40, 40);
  Mesh square;
  // At z = 100 mm, x = X: pixel centres at integers fall on the diagonal.
  square.vertices_mm = {{0, 0, 0}, {40, 0, 0}, {40, 40, 0}, {0, 40, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  WindowRasterizer rasterizer(square);
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 100));
  RenderWindow window;
  window.x0 = 0.5;  // output pixel centre col + 0.5 is image x = col + 0.5
  window.y0 = 0.5;
  window.width = window.height = 40;
  window.output_width = window.output_height = 40;
  const RenderOutput out = rasterizer.Render(camera, pose, window);
  EXPECT_EQ(cv::countNonZero(out.label), 40 * 40);
}

// The near plane cuts a plate that reaches behind the camera: what lies in
// front of 10 mm is drawn, the rest is not, and a mesh behind the camera
// draws nothing.
TEST(WindowRasterizerTest, ClipsAtTheNearPlane) {
  const Camera camera(100, 100, 50, 50, 100, 100);
  Mesh plate;
  // A plate tilted from z = -100 (behind) to z = +300 mm along y.
  plate.vertices_mm = {
      {-50, -200, -100}, {50, -200, -100}, {50, 200, 300}, {-50, 200, 300}};
  plate.triangles = {{0, 1, 2}, {0, 2, 3}};
  WindowRasterizer rasterizer(plate);
  RenderWindow window;
  window.width = window.height = 100;
  window.output_width = window.output_height = 100;
  const RenderOutput out = rasterizer.Render(camera, Pose(), window);
  int drawn = 0;
  for (int row = 0; row < 100; ++row) {
    for (int col = 0; col < 100; ++col) {
      if (out.label.at<uint16_t>(row, col) == 0) continue;
      ++drawn;
      EXPECT_GE(out.depth_mm.at<float>(row, col), 10.0f - 1e-3f);
    }
  }
  EXPECT_GT(drawn, 0);

  const Pose behind(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -500));
  const Mesh sphere = SphereMesh(Eigen::Vector3f::Zero(), 50, 8, 16);
  WindowRasterizer sphere_rasterizer(sphere);
  EXPECT_EQ(
      cv::countNonZero(sphere_rasterizer.Render(camera, behind, window).label),
      0);
}

// A cube of side 2 half_mm centred on the origin, its 12 triangles wound
// counter-clockwise seen from outside.
Mesh CubeMesh(float half_mm) {
  Mesh cube;
  for (int i = 0; i < 8; ++i) {
    cube.vertices_mm.emplace_back(i & 1 ? half_mm : -half_mm,
                                  i & 2 ? half_mm : -half_mm,
                                  i & 4 ? half_mm : -half_mm);
  }
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                    {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                    {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return cube;
}

// Culling the back faces of a closed mesh changes no pixel: the cube, the
// cube wound the other way and the cube made open by one more triangle
// (far outside the window, so drawn two-sided) render the same.
TEST(WindowRasterizerTest, CullsAClosedMeshsBackFacesWithoutChangingTheRender) {
  const Camera camera = LmoCamera();
  const Mesh cube = CubeMesh(40);
  Mesh reversed = cube;
  for (Eigen::Vector3i& t : reversed.triangles) std::swap(t[1], t[2]);
  Mesh open = cube;
  open.vertices_mm.push_back({5000, 5000, 0});
  open.vertices_mm.push_back({5001, 5000, 0});
  open.vertices_mm.push_back({5000, 5001, 0});
  open.triangles.push_back({8, 9, 10});
  WindowRasterizer culled(cube), culled_reversed(reversed), two_sided(open);
  EXPECT_TRUE(culled.culls_back_faces());
  EXPECT_TRUE(culled_reversed.culls_back_faces());
  EXPECT_FALSE(two_sided.culls_back_faces());
  Rng rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    const Pose pose(
        Eigen::AngleAxisd(rng.Uniform(0, 3.0), axis).toRotationMatrix(),
        Eigen::Vector3d(rng.Uniform(-30, 30), rng.Uniform(-30, 30),
                        rng.Uniform(400, 900)));
    const RenderWindow window =
        WindowAround(camera, pose.translation_mm(), 150, 128);
    const RenderOutput expected = two_sided.Render(camera, pose, window);
    ASSERT_GT(cv::countNonZero(expected.label), 100) << "trial " << trial;
    for (WindowRasterizer* rasterizer : {&culled, &culled_reversed}) {
      const RenderOutput actual = rasterizer->Render(camera, pose, window);
      EXPECT_EQ(cv::norm(actual.label, expected.label, cv::NORM_INF), 0)
          << "trial " << trial;
      // Where a back face meets a front face on the silhouette, the two
      // interpolate the shared edge's depth to float rounding.
      EXPECT_LT(cv::norm(actual.depth_mm, expected.depth_mm, cv::NORM_INF),
                0.01)
          << "trial " << trial;
    }
  }
}

// A triangle reaching far beyond the window (here a million pixels) is cut
// to the guard band and still covers the window exactly.
TEST(WindowRasterizerTest, ClipsHugeTrianglesToTheGuardBand) {
  const Camera camera(100, 100, 50, 50, 100, 100);
  const Mesh plate =
      PlateMesh(-5e6, -5e6, 5e6, 5e6, 0, Eigen::Vector3f::Ones());
  WindowRasterizer rasterizer(plate);
  RenderWindow window;
  window.width = window.height = 100;
  window.output_width = window.output_height = 100;
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 500));
  const RenderOutput out = rasterizer.Render(camera, pose, window);
  EXPECT_EQ(cv::countNonZero(out.label), 100 * 100);
  for (int row = 0; row < 100; row += 9) {
    for (int col = 0; col < 100; col += 9) {
      EXPECT_NEAR(out.depth_mm.at<float>(row, col), 500.0f, 1e-3f);
    }
  }
}

TEST(WindowRasterizerTest, RejectsBadMeshesAndEmptyWindows) {
  EXPECT_THROW(WindowRasterizer{Mesh()}, Error);
  Mesh bad = PlateMesh(0, 0, 1, 1, 0, Eigen::Vector3f::Ones());
  bad.triangles.push_back(Eigen::Vector3i(0, 1, 4));
  EXPECT_THROW(WindowRasterizer{bad}, Error);
  Mesh nan = PlateMesh(0, 0, 1, 1, 0, Eigen::Vector3f::Ones());
  nan.vertices_mm[2].x() = NAN;
  EXPECT_THROW(WindowRasterizer{nan}, Error);

  WindowRasterizer rasterizer(
      PlateMesh(0, 0, 1, 1, 0, Eigen::Vector3f::Ones()));
  RenderWindow empty;
  EXPECT_THROW(rasterizer.Render(LmoCamera(), Pose(), empty), Error);
}

}  // namespace
}  // namespace posesynth

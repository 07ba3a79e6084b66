#include "posesynth/render/renderer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "posesynth/core/error.h"
#include "test_meshes.h"

namespace posesynth {
namespace {

// LM-O's Kinect intrinsics.
Camera LmoCamera() {
  return Camera(572.4114, 573.57043, 325.2611, 242.04899, 640, 480);
}

Pose RotatedPose(double angle_rad, const Eigen::Vector3d& axis,
                 const Eigen::Vector3d& t_mm) {
  return Pose(
      Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix(), t_mm);
}

int CountNonZero16(const cv::Mat& label) { return cv::countNonZero(label); }

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type() || !a.isContinuous() ||
      !b.isContinuous()) {
    return false;
  }
  return std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

bool Identical(const RenderOutput& a, const RenderOutput& b) {
  return Identical(a.depth_mm, b.depth_mm) &&
         Identical(a.object_coordinates_mm, b.object_coordinates_mm) &&
         Identical(a.label, b.label) && Identical(a.color, b.color);
}

// For every labelled pixel: its object coordinate X, moved by the pose,
// projects onto the point the pixel samples, and the depth is its camera z.
// Returns the number of labelled pixels; counts coordinates below zero.
int ExpectCoordinatesOnTheirPixels(const Camera& camera, const Pose& pose,
                                   const RenderWindow& window,
                                   const RenderOutput& out,
                                   Eigen::Vector3i* negative_count) {
  const double scale_x = window.width / window.output_width;
  const double scale_y = window.height / window.output_height;
  double max_error_px = 0.0, max_depth_error_mm = 0.0;
  int labelled = 0;
  *negative_count = Eigen::Vector3i::Zero();
  for (int row = 0; row < out.label.rows; ++row) {
    for (int col = 0; col < out.label.cols; ++col) {
      const cv::Vec3f x = out.object_coordinates_mm.at<cv::Vec3f>(row, col);
      const float depth = out.depth_mm.at<float>(row, col);
      if (out.label.at<uint16_t>(row, col) == 0) {
        EXPECT_EQ(depth, 0.0f);
        EXPECT_EQ(cv::norm(x), 0.0);
        continue;
      }
      ++labelled;
      const Eigen::Vector3d object_point(x[0], x[1], x[2]);
      for (int k = 0; k < 3; ++k) (*negative_count)[k] += x[k] < 0.0f;
      const Eigen::Vector3d camera_point = pose * object_point;
      const Eigen::Vector2d uv = camera.Project(camera_point);
      const Eigen::Vector2d sample(window.x0 - 0.5 + (col + 0.5) * scale_x,
                                   window.y0 - 0.5 + (row + 0.5) * scale_y);
      max_error_px =
          std::max(max_error_px, (uv - sample).cwiseAbs().maxCoeff());
      max_depth_error_mm =
          std::max(max_depth_error_mm, std::abs(depth - camera_point.z()));
    }
  }
  EXPECT_LT(max_error_px, 0.01);
  EXPECT_LT(max_depth_error_mm, 0.01);
  ::testing::Test::RecordProperty("max_reprojection_error_px",
                                  std::to_string(max_error_px));
  ::testing::Test::RecordProperty("max_depth_error_mm",
                                  std::to_string(max_depth_error_mm));
  return labelled;
}

TEST(RendererTest, ObjectCoordinatesProjectOntoTheirOwnPixel) {
  const Camera camera = LmoCamera();
  Renderer renderer(640, 480);
  // A sphere around an off-centre point, so that all three coordinates take
  // both signs.
  const int mesh_id = renderer.AddMesh(
      SphereMesh(Eigen::Vector3f(10.0f, -5.0f, 20.0f), 60.0f, 48, 96));
  const Pose pose = RotatedPose(0.7, Eigen::Vector3d(1, 2, -0.5),
                                Eigen::Vector3d(35, -20, 650));
  const RenderOutput out = renderer.Render(camera, {{mesh_id, pose, 3}});
  ASSERT_EQ(out.depth_mm.type(), CV_32FC1);
  ASSERT_EQ(out.object_coordinates_mm.type(), CV_32FC3);
  ASSERT_EQ(out.label.type(), CV_16UC1);
  ASSERT_EQ(out.color.type(), CV_8UC3);
  ASSERT_EQ(out.label.size(), cv::Size(640, 480));

  RenderWindow full;
  full.width = 640;
  full.height = 480;
  full.output_width = 640;
  full.output_height = 480;
  Eigen::Vector3i negative;
  const int labelled =
      ExpectCoordinatesOnTheirPixels(camera, pose, full, out, &negative);
  // The sphere's projected area, pi (f r / z)^2, is about 8000 px.
  EXPECT_GT(labelled, 7000);
  EXPECT_LT(labelled, 9500);
  for (int k = 0; k < 3; ++k) EXPECT_GT(negative[k], 1000) << "axis " << k;
  // The label is the object's.
  double max_label = 0.0;
  cv::minMaxLoc(out.label, nullptr, &max_label);
  EXPECT_EQ(max_label, 3.0);
}

TEST(RendererTest, CropWindowSamplesTheStatedImagePoints) {
  const Camera camera = LmoCamera();
  Renderer renderer(128, 128);
  const int mesh_id = renderer.AddMesh(
      SphereMesh(Eigen::Vector3f(-15.0f, 5.0f, 0.0f), 50.0f, 32, 64));
  const Pose pose = RotatedPose(-1.1, Eigen::Vector3d(0.3, -1, 0.2),
                                Eigen::Vector3d(-40, 30, 720));
  RenderWindow window;
  window.x0 = 231.37;
  window.y0 = 218.81;
  window.width = 141.3;
  window.height = 97.6;
  window.output_width = 100;
  window.output_height = 80;
  const RenderOutput out =
      renderer.RenderCrop(camera, {{mesh_id, pose, 1}}, window);
  ASSERT_EQ(out.label.size(), cv::Size(100, 80));
  Eigen::Vector3i negative;
  const int labelled =
      ExpectCoordinatesOnTheirPixels(camera, pose, window, out, &negative);
  EXPECT_GT(labelled, 1000);
  for (int k = 0; k < 3; ++k) EXPECT_GT(negative[k], 100) << "axis " << k;
}

TEST(RendererTest, PlateCoversThePixelCentresInsideItsProjection) {
  const Camera camera = LmoCamera();
  Renderer renderer(640, 480);
  const float x0 = -50.3f, y0 = -30.7f, x1 = 40.2f, y1 = 35.1f;
  const int mesh_id = renderer.AddMesh(
      PlateMesh(x0, y0, x1, y1, 0.0f, Eigen::Vector3f(1.0f, 0.5f, 0.25f)));
  const Eigen::Vector3d t(3, 7, 800);
  const RenderOutput out = renderer.Render(
      camera, {{mesh_id, Pose(Eigen::Matrix3d::Identity(), t), 1}});
  // The plate faces the camera; its projection is the rectangle between the
  // projected corners, and a pixel is covered iff its centre lies inside.
  const Eigen::Vector2d corner0 =
      camera.Project(t + Eigen::Vector3d(x0, y0, 0));
  const Eigen::Vector2d corner1 =
      camera.Project(t + Eigen::Vector3d(x1, y1, 0));
  int mismatches = 0;
  for (int row = 0; row < 480; ++row) {
    for (int col = 0; col < 640; ++col) {
      const bool inside = col > corner0.x() && col < corner1.x() &&
                          row > corner0.y() && row < corner1.y();
      const bool labelled = out.label.at<uint16_t>(row, col) == 1;
      mismatches += inside != labelled;
      if (labelled) {
        ASSERT_NEAR(out.depth_mm.at<float>(row, col), 800.0f, 0.01f);
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  // Lit from the camera: colour * (ambient + diffuse) = (1, 0.5, 0.25), BGR.
  const cv::Point centre(std::lround(0.5 * (corner0.x() + corner1.x())),
                         std::lround(0.5 * (corner0.y() + corner1.y())));
  const cv::Vec3b lit = out.color.at<cv::Vec3b>(centre);
  EXPECT_NEAR(lit[0], 64, 1);
  EXPECT_NEAR(lit[1], 128, 1);
  EXPECT_NEAR(lit[2], 255, 1);
  EXPECT_EQ(out.color.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
}

TEST(RendererTest, ShadingIsLambertPlusAmbientAndTwoSided) {
  const Camera camera = LmoCamera();
  Renderer renderer(640, 480);
  const Eigen::Vector3f color(1.0f, 0.5f, 0.25f);
  const int facing = renderer.AddMesh(
      PlateMesh(-20, -20, 20, 20, 0.0f, color, /*normal_z=*/-1.0f));
  const int away = renderer.AddMesh(
      PlateMesh(-20, -20, 20, 20, 0.0f, color, /*normal_z=*/1.0f));
  Mesh bare = PlateMesh(-20, -20, 20, 20, 0.0f, color);
  bare.normals.clear();
  bare.colors.clear();
  const int grey = renderer.AddMesh(bare);
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 500));
  const cv::Point centre(325, 242);
  auto shaded = [&](int mesh_id, const Eigen::Vector3d& light) {
    ShadingOptions shading;
    shading.ambient_rgb = Eigen::Vector3d::Constant(0.3);
    shading.lights = {{light, Eigen::Vector3d::Constant(0.5)}};
    return renderer.Render(camera, {{mesh_id, pose, 1}}, shading)
        .color.at<cv::Vec3b>(centre);
  };
  // n = (0, 0, -1) towards the camera. Light 60 degrees off the normal:
  // shade = 0.3 + 0.5 cos 60 = 0.55.
  const Eigen::Vector3d oblique(std::sin(M_PI / 3), 0.0, -std::cos(M_PI / 3));
  for (int mesh_id : {facing, away}) {
    const cv::Vec3b c = shaded(mesh_id, oblique);
    EXPECT_NEAR(c[2], 255 * 0.55, 1.0) << "mesh " << mesh_id;
    EXPECT_NEAR(c[1], 255 * 0.55 * 0.5, 1.0) << "mesh " << mesh_id;
    EXPECT_NEAR(c[0], 255 * 0.55 * 0.25, 1.0) << "mesh " << mesh_id;
    // A light behind the surface leaves the ambient term.
    const cv::Vec3b dark = shaded(mesh_id, Eigen::Vector3d(0, 0, 1));
    EXPECT_NEAR(dark[2], 255 * 0.3, 1.0) << "mesh " << mesh_id;
  }
  // Without colours and normals: grey 0.7, normals from the triangles.
  const cv::Vec3b g = shaded(grey, Eigen::Vector3d(0, 0, -1));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(g[k], 255 * 0.7 * 0.8, 1.0);
}

TEST(RendererTest, LightsAddUpPerChannel) {
  const Camera camera = LmoCamera();
  Renderer renderer(640, 480);
  const int white = renderer.AddMesh(PlateMesh(
      -20, -20, 20, 20, 0.0f, Eigen::Vector3f::Ones(), /*normal_z=*/-1.0f));
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 500));
  const cv::Point centre(325, 242);
  // n = (0, 0, -1). A warm light 60 degrees off the normal (cos 0.5) and a
  // cool one along it, over a bluish ambient term:
  //   R = 0.1 + 0.6 * 0.5 + 0.2 = 0.6, G = 0.1 + 0.4 * 0.5 + 0.3 = 0.6,
  //   B = 0.2 + 0.2 * 0.5 + 0.4 = 0.7.
  ShadingOptions shading;
  shading.ambient_rgb = Eigen::Vector3d(0.1, 0.1, 0.2);
  shading.lights = {
      {Eigen::Vector3d(std::sin(M_PI / 3), 0.0, -std::cos(M_PI / 3)),
       Eigen::Vector3d(0.6, 0.4, 0.2)},
      {Eigen::Vector3d(0, 0, -2), Eigen::Vector3d(0.2, 0.3, 0.4)}};
  const cv::Vec3b c = renderer.Render(camera, {{white, pose, 1}}, shading)
                          .color.at<cv::Vec3b>(centre);
  EXPECT_NEAR(c[2], 255 * 0.6, 1.0);
  EXPECT_NEAR(c[1], 255 * 0.6, 1.0);
  EXPECT_NEAR(c[0], 255 * 0.7, 1.0);
  // No lights: the ambient term alone.
  shading.lights.clear();
  const cv::Vec3b ambient = renderer.Render(camera, {{white, pose, 1}}, shading)
                                .color.at<cv::Vec3b>(centre);
  EXPECT_NEAR(ambient[2], 255 * 0.1, 1.0);
  EXPECT_NEAR(ambient[0], 255 * 0.2, 1.0);
  // The default is one white light at the camera: 0.4 + 0.6 = 1.
  const cv::Vec3b lit =
      renderer.Render(camera, {{white, pose, 1}}).color.at<cv::Vec3b>(centre);
  EXPECT_EQ(lit, cv::Vec3b(255, 255, 255));
}

TEST(RendererTest, RefusesTooManyOrNonFiniteLights) {
  Renderer renderer(320, 240);
  const int mesh_id =
      renderer.AddMesh(SphereMesh(Eigen::Vector3f::Zero(), 50, 8, 16));
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 500));
  const Camera camera(300, 300, 160, 120, 320, 240);
  auto message = [&](const ShadingOptions& shading) {
    try {
      renderer.Render(camera, {{mesh_id, pose, 1}}, shading);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ShadingOptions many;
  many.lights.assign(ShadingOptions::kMaxLights + 1, DirectionalLight());
  EXPECT_EQ(message(many), "Renderer: 5 lights, at most 4");
  ShadingOptions zero;
  zero.lights = {DirectionalLight(),
                 {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}};
  EXPECT_EQ(message(zero),
            "Renderer: light 1 has a zero or non-finite direction or strength");
  ShadingOptions nan_strength;
  nan_strength.lights[0].rgb.y() = std::nan("");
  EXPECT_EQ(message(nan_strength),
            "Renderer: light 0 has a zero or non-finite direction or strength");
  ShadingOptions nan_ambient;
  nan_ambient.ambient_rgb.x() = std::nan("");
  EXPECT_EQ(message(nan_ambient), "Renderer: the ambient term is not finite");
  EXPECT_GT(CountNonZero16(renderer.Render(camera, {{mesh_id, pose, 1}}).label),
            1000);
}

TEST(RendererTest, FrontMostObjectGivesLabelAndDepth) {
  const Camera camera = LmoCamera();
  Renderer renderer(640, 480);
  // Two interpenetrating spheres: which one is in front changes across the
  // image, along a curve that no draw order gets right without depth test.
  const int a =
      renderer.AddMesh(SphereMesh(Eigen::Vector3f::Zero(), 60, 32, 64));
  const int b =
      renderer.AddMesh(SphereMesh(Eigen::Vector3f::Zero(), 60, 32, 64));
  const Pose pose_a(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 650));
  const Pose pose_b(Eigen::Matrix3d::Identity(), Eigen::Vector3d(50, 0, 660));
  const RenderOutput only_a = renderer.Render(camera, {{a, pose_a, 1}});
  const RenderOutput only_b = renderer.Render(camera, {{b, pose_b, 2}});
  const RenderOutput ab =
      renderer.Render(camera, {{a, pose_a, 1}, {b, pose_b, 2}});
  const RenderOutput ba =
      renderer.Render(camera, {{b, pose_b, 2}, {a, pose_a, 1}});
  int front_a = 0, front_b = 0, wrong = 0;
  for (int row = 0; row < 480; ++row) {
    for (int col = 0; col < 640; ++col) {
      const float da = only_a.depth_mm.at<float>(row, col);
      const float db = only_b.depth_mm.at<float>(row, col);
      if (da == 0 && db == 0) {
        wrong += ab.label.at<uint16_t>(row, col) != 0 ||
                 ab.depth_mm.at<float>(row, col) != 0;
        continue;
      }
      const bool a_in_front = db == 0 || (da != 0 && da < db);
      if (std::abs(da - db) < 0.01f) continue;  // the intersection curve
      const int expected = a_in_front ? 1 : 2;
      const float expected_depth = a_in_front ? da : db;
      // Either draw order gives the front-most surface.
      for (const RenderOutput* out : {&ab, &ba}) {
        wrong += out->label.at<uint16_t>(row, col) != expected ||
                 std::abs(out->depth_mm.at<float>(row, col) - expected_depth) >
                     1e-3f;
      }
      front_a += da != 0 && db != 0 && expected == 1;
      front_b += da != 0 && db != 0 && expected == 2;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(front_a, 500);
  EXPECT_GT(front_b, 500);
}

TEST(RendererTest, PoseBehindTheCameraOrBeyondFarRendersNothing) {
  const Camera camera = LmoCamera();
  Renderer renderer(640, 480);
  const int mesh_id =
      renderer.AddMesh(SphereMesh(Eigen::Vector3f::Zero(), 80, 16, 32));
  for (const Eigen::Vector3d& t :
       {Eigen::Vector3d(0, 0, -500), Eigen::Vector3d(10, -20, -90),
        Eigen::Vector3d(0, 0, 20000)}) {
    const RenderOutput out = renderer.Render(
        camera, {{mesh_id, Pose(Eigen::Matrix3d::Identity(), t), 1}});
    EXPECT_EQ(CountNonZero16(out.label), 0) << t.transpose();
    EXPECT_EQ(cv::countNonZero(out.depth_mm), 0) << t.transpose();
    EXPECT_EQ(cv::countNonZero(out.color.reshape(1)), 0) << t.transpose();
  }
  // The same sphere in front of the camera is seen.
  const RenderOutput seen = renderer.Render(
      camera,
      {{mesh_id, Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 500)),
        1}});
  EXPECT_GT(CountNonZero16(seen.label), 1000);
}

class CropTest : public ::testing::Test {
 protected:
  void SetUp() override {
    renderer_ = std::make_unique<Renderer>(640, 480);
    const int a = renderer_->AddMesh(
        SphereMesh(Eigen::Vector3f(5.0f, 0.0f, -10.0f), 55, 32, 64));
    const int b = renderer_->AddMesh(
        PlateMesh(-70, -60, 80, 50, 0.0f, Eigen::Vector3f(0.2f, 0.9f, 0.4f)));
    objects_ = {{a,
                 RotatedPose(0.4, Eigen::Vector3d(1, 1, 0),
                             Eigen::Vector3d(-10, 15, 600)),
                 1},
                {b,
                 RotatedPose(0.5, Eigen::Vector3d(1, -0.3, 0.2),
                             Eigen::Vector3d(5, -5, 660)),
                 2}};
    full_ = renderer_->Render(camera_, objects_);
  }

  const Camera camera_ = LmoCamera();
  std::unique_ptr<Renderer> renderer_;
  std::vector<RenderObject> objects_;
  RenderOutput full_;
};

TEST_F(CropTest, WindowOnPixelCentresEqualsTheFullRender) {
  // Scale 2 with x0, y0 at half pixels: output pixel (col, row) samples the
  // image point (x0 + 0.5 + 2 col, y0 + 0.5 + 2 row), a pixel centre.
  RenderWindow window;
  window.x0 = 210.5;
  window.y0 = 140.5;
  window.width = 240;
  window.height = 200;
  window.output_width = 120;
  window.output_height = 100;
  const RenderOutput crop = renderer_->RenderCrop(camera_, objects_, window);
  int labelled = 0, label_differs = 0;
  double max_depth_diff_mm = 0.0, max_coordinate_diff_mm = 0.0;
  for (int row = 0; row < window.output_height; ++row) {
    for (int col = 0; col < window.output_width; ++col) {
      const cv::Point image_pixel(211 + 2 * col, 141 + 2 * row);
      const int label = crop.label.at<uint16_t>(row, col);
      const int full_label = full_.label.at<uint16_t>(image_pixel);
      labelled += label != 0;
      if (label != full_label) {
        ++label_differs;
        continue;
      }
      if (label == 0) continue;
      max_depth_diff_mm = std::max<double>(
          max_depth_diff_mm, std::abs(crop.depth_mm.at<float>(row, col) -
                                      full_.depth_mm.at<float>(image_pixel)));
      max_coordinate_diff_mm = std::max(
          max_coordinate_diff_mm,
          cv::norm(crop.object_coordinates_mm.at<cv::Vec3f>(row, col) -
                   full_.object_coordinates_mm.at<cv::Vec3f>(image_pixel)));
    }
  }
  EXPECT_GT(labelled, 3000);
  // Coverage of a pixel centre lying exactly on an edge may differ.
  EXPECT_LE(label_differs, labelled / 200);
  EXPECT_LT(max_depth_diff_mm, 0.01);
  EXPECT_LT(max_coordinate_diff_mm, 0.01);
}

TEST_F(CropTest, TwoRenderersInTwoThreadsGiveTheImagesOfOne) {
  std::vector<Pose> poses;
  for (int k = 0; k < 6; ++k) {
    poses.push_back(
        RotatedPose(0.5 * k, Eigen::Vector3d(1, 0.5 * k, 0.2),
                    Eigen::Vector3d(10 * k - 30, 5 * k, 550 + 20 * k)));
  }
  const Mesh sphere =
      SphereMesh(Eigen::Vector3f(5.0f, 0.0f, -10.0f), 55, 32, 64);
  std::vector<RenderOutput> reference;
  for (const Pose& pose : poses) {
    reference.push_back(
        renderer_->Render(camera_, {{0, pose, 1}, objects_[1]}));
  }
  std::vector<std::vector<RenderOutput>> results(2);
  std::vector<std::exception_ptr> errors(2);
  std::vector<std::thread> threads;
  for (int thread = 0; thread < 2; ++thread) {
    threads.emplace_back([&, thread] {
      try {
        Renderer renderer(640, 480);
        renderer.AddMesh(sphere);
        renderer.AddMesh(PlateMesh(-70, -60, 80, 50, 0.0f,
                                   Eigen::Vector3f(0.2f, 0.9f, 0.4f)));
        for (int repeat = 0; repeat < 3; ++repeat) {
          for (const Pose& pose : poses) {
            results[thread].push_back(
                renderer.Render(camera_, {{0, pose, 1}, objects_[1]}));
          }
        }
      } catch (...) {
        errors[thread] = std::current_exception();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int thread = 0; thread < 2; ++thread) {
    if (errors[thread]) std::rethrow_exception(errors[thread]);
    ASSERT_EQ(results[thread].size(), 3 * poses.size());
    for (size_t i = 0; i < results[thread].size(); ++i) {
      EXPECT_TRUE(Identical(results[thread][i], reference[i % poses.size()]))
          << "thread " << thread << " render " << i;
    }
  }
}

TEST(RendererTest, RenderersSharingAThreadKeepTheirOwnMeshes) {
  const Camera camera = LmoCamera();
  Renderer sphere_renderer(640, 480);
  Renderer plate_renderer(640, 480);
  ASSERT_EQ(
      sphere_renderer.AddMesh(SphereMesh(Eigen::Vector3f::Zero(), 50, 16, 32)),
      0);
  ASSERT_EQ(plate_renderer.AddMesh(
                PlateMesh(-60, -40, 60, 40, 0.0f, Eigen::Vector3f(1, 1, 1))),
            0);
  const std::vector<RenderObject> objects = {
      {0, Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 600)), 1}};
  const RenderOutput sphere = sphere_renderer.Render(camera, objects);
  const RenderOutput plate = plate_renderer.Render(camera, objects);
  EXPECT_FALSE(Identical(sphere.label, plate.label));
  for (int repeat = 0; repeat < 2; ++repeat) {
    EXPECT_TRUE(Identical(sphere_renderer.Render(camera, objects), sphere));
    EXPECT_TRUE(Identical(plate_renderer.Render(camera, objects), plate));
  }
}

TEST(RendererTest, BadInputThrows) {
  EXPECT_THROW(Renderer(0, 100), Error);
  Renderer renderer(320, 240);
  Mesh mesh = SphereMesh(Eigen::Vector3f::Zero(), 50, 8, 16);
  Mesh bad_index = mesh;
  bad_index.triangles[3] =
      Eigen::Vector3i(0, 1, static_cast<int>(mesh.vertices_mm.size()));
  EXPECT_THROW(renderer.AddMesh(bad_index), Error);
  Mesh bad_normals = mesh;
  bad_normals.normals.pop_back();
  EXPECT_THROW(renderer.AddMesh(bad_normals), Error);
  EXPECT_THROW(renderer.AddMesh(Mesh()), Error);
  const int mesh_id = renderer.AddMesh(mesh);
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 500));
  const Camera small(300, 300, 160, 120, 320, 240);
  EXPECT_THROW(renderer.Render(small, {{mesh_id + 1, pose, 1}}), Error);
  EXPECT_THROW(renderer.Render(LmoCamera(), {{mesh_id, pose, 1}}), Error);
  RenderWindow window;
  EXPECT_THROW(renderer.RenderCrop(small, {{mesh_id, pose, 1}}, window), Error);
  window.width = window.height = 50;
  window.output_width = 400;
  window.output_height = 50;
  EXPECT_THROW(renderer.RenderCrop(small, {{mesh_id, pose, 1}}, window), Error);
  // The renderer still works after refusing.
  EXPECT_GT(CountNonZero16(renderer.Render(small, {{mesh_id, pose, 1}}).label),
            1000);
}

}  // namespace
}  // namespace posesynth

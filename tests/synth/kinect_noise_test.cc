#include "posesynth/synth/kinect_noise.h"

#include <gtest/gtest.h>

#include <cmath>

#include "posesynth/core/error.h"
#include "posesynth/render/renderer.h"
#include "posesynth/synth/dataset_generator.h"
#include "posesynth/synth/primitive_meshes.h"

namespace posesynth {
namespace {

// Depth of the plane through (0, 0, z0) with unit normal n, per pixel.
cv::Mat PlaneDepth(const Camera& camera, double z0_mm,
                   const Eigen::Vector3d& normal) {
  cv::Mat depth(camera.height(), camera.width(), CV_32FC1);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const Eigen::Vector3d ray((x - camera.cx()) / camera.fx(),
                                (y - camera.cy()) / camera.fy(), 1.0);
      depth.at<float>(y, x) =
          static_cast<float>(normal.z() * z0_mm / normal.dot(ray));
    }
  }
  return depth;
}

KinectNoiseConfig NoDropout() {
  KinectNoiseConfig config;
  config.dropout_probability = 0.0;
  return config;
}

TEST(KinectNoiseModel, AxialSigmaIsNguyensFormula) {
  const KinectNoiseModel model{KinectNoiseConfig()};
  EXPECT_NEAR(model.AxialSigmaMm(400.0), 1.2, 1e-12);
  EXPECT_NEAR(model.AxialSigmaMm(1400.0), 1.2 + 1.9 * 1.0, 1e-12);
  EXPECT_NEAR(model.AxialSigmaMm(2400.0), 1.2 + 1.9 * 4.0, 1e-12);
}

TEST(KinectNoiseModel, QuantizesDisparityToEighthsOfAPixel) {
  const KinectNoiseModel model{KinectNoiseConfig()};
  const double fb = 572.4114 * 75.0;
  for (double z : {523.7, 1000.0, 1733.3}) {
    const double zq = model.QuantizeMm(z);
    const double eighths = 8.0 * fb / zq;
    EXPECT_NEAR(eighths, std::round(eighths), 1e-6) << z;
    EXPECT_LE(std::abs(zq - z), 0.5 * model.DisparityStepMm(z) * 1.01) << z;
  }
  EXPECT_NEAR(model.DisparityStepMm(1000.0), 1e6 / (8.0 * fb), 1e-9);
}

// On a fronto-parallel plane the measured depth deviates from the true one
// with Nguyen's sigma_z (Gaussian part and quantisation together).
TEST(KinectNoiseModel, NoiseOnAFlatPlaneHasTheSigmaOfTheFormula) {
  const Camera camera = KinectCamera(160, 120);
  const KinectNoiseModel model(NoDropout());
  Rng rng(7);
  for (double z0 : {600.0, 1000.0, 1400.0}) {
    const cv::Mat depth = PlaneDepth(camera, z0, Eigen::Vector3d::UnitZ());
    const cv::Mat no_shadow(depth.size(), CV_8UC1, cv::Scalar(0));
    const cv::Mat measured = model.Apply(depth, no_shadow, camera, rng);
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int y = 0; y < depth.rows; ++y) {
      for (int x = 0; x < depth.cols; ++x) {
        if (measured.at<float>(y, x) <= 0) continue;
        const double e = measured.at<float>(y, x) - depth.at<float>(y, x);
        sum += e;
        sum2 += e * e;
        ++n;
      }
    }
    ASSERT_GT(n, 0.95 * depth.total()) << z0;
    const double mean = sum / n;
    const double sigma = std::sqrt(sum2 / n - mean * mean);
    const double expected = model.AxialSigmaMm(z0);
    EXPECT_NEAR(sigma, expected, 0.1 * expected) << "z = " << z0;
    EXPECT_LT(std::abs(mean), 0.1 * expected) << "z = " << z0;
  }
}

TEST(KinectNoiseModel, GrazingSurfacesLoseTheirDepth) {
  // 640x480: neighbouring pixels of the steep plane stay within a few
  // percent of each other in depth near the image's centre column.
  const Camera camera = KinectCamera(640, 480);
  const KinectNoiseModel model(NoDropout());
  Rng rng(3);
  auto valid_fraction = [&](double angle_deg) {
    const double a = angle_deg * M_PI / 180.0;
    const Eigen::Vector3d normal(-std::sin(a), 0.0, std::cos(a));
    const cv::Mat depth = PlaneDepth(camera, 1000.0, normal);
    const cv::Mat no_shadow(depth.size(), CV_8UC1, cv::Scalar(0));
    const cv::Mat measured = model.Apply(depth, no_shadow, camera, rng);
    // Columns within 10 px of the principal point: depth 0.75-1.5 m.
    const int cx = static_cast<int>(camera.cx());
    const cv::Mat centre = measured.colRange(cx - 10, cx + 10);
    return cv::countNonZero(centre > 0) / static_cast<double>(centre.total());
  };
  EXPECT_GT(valid_fraction(30.0), 0.99);
  EXPECT_GT(valid_fraction(60.0), 0.99);
  EXPECT_LT(valid_fraction(87.0), 0.01);
}

TEST(KinectNoiseModel, RandomDropoutHasItsProbability) {
  KinectNoiseConfig config;
  config.dropout_probability = 0.05;
  const KinectNoiseModel model(config);
  const Camera camera = KinectCamera(160, 120);
  const cv::Mat depth = PlaneDepth(camera, 900.0, Eigen::Vector3d::UnitZ());
  const cv::Mat no_shadow(depth.size(), CV_8UC1, cv::Scalar(0));
  Rng rng(5);
  const cv::Mat measured = model.Apply(depth, no_shadow, camera, rng);
  const double missing =
      1.0 - cv::countNonZero(measured > 0) / static_cast<double>(depth.total());
  // 19200 pixels: the binomial standard deviation is 0.0016.
  EXPECT_NEAR(missing, 0.05, 0.008);
}

// A box 800 mm away in front of a wall at 1000 mm: the projector, 75 mm to
// the camera's right, cannot light a band of the wall left of the box of
// width f b (1/z_box - 1/z_wall) px; the right side is lit.
TEST(KinectNoiseModel, ProjectorShadowLiesLeftOfABox) {
  const Camera camera = KinectCamera(320, 240);
  Renderer renderer(camera.width(), camera.height());
  Rng rng(11);
  const int wall = renderer.AddMesh(MakeTexturedPlane(3000.0f, 8, rng));
  const int box = renderer.AddMesh(MakeBox(
      Eigen::Vector3f(150, 150, 100), Eigen::Vector3f(0.5, 0.5, 0.5), rng));
  const Eigen::Matrix3d facing =
      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::vector<RenderObject> objects = {
      {wall, Pose(facing, Eigen::Vector3d(0, 0, 1000)), 1},
      {box, Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 850)), 2}};
  const KinectNoiseModel model(NoDropout());
  const RenderOutput seen = renderer.Render(camera, objects);
  std::vector<RenderObject> from_projector = objects;
  for (RenderObject& o : from_projector) {
    o.pose = model.ProjectorFromCamera() * o.pose;
  }
  const cv::Mat projector_depth =
      renderer.Render(camera, from_projector).depth_mm;
  const cv::Mat shadow =
      model.ShadowMask(seen.depth_mm, projector_depth, camera);

  // The box's front face (z = 800 mm) spans columns where label == 2.
  const int row = static_cast<int>(camera.cy());
  int left = -1, right = -1;
  for (int x = 0; x < camera.width(); ++x) {
    if (seen.label.at<uint16_t>(row, x) == 2) {
      if (left < 0) left = x;
      right = x;
    }
  }
  ASSERT_GT(left, 0);
  const double expected_px = camera.fx() * 75.0 * (1.0 / 800.0 - 1.0 / 1000.0);
  // Near the box (the image's left border, which the projector does not
  // reach either, lies farther out).
  const int band = static_cast<int>(3 * expected_px);
  int shadow_left = 0, shadow_right = 0;
  for (int x = left - band; x <= right + band; ++x) {
    if (!shadow.at<uint8_t>(row, x)) continue;
    if (x < left) ++shadow_left;
    if (x > right) ++shadow_right;
  }
  EXPECT_NEAR(shadow_left, expected_px, 1.5);
  EXPECT_EQ(shadow_right, 0);
  for (int x = left - static_cast<int>(expected_px) + 1; x < left; ++x) {
    EXPECT_TRUE(shadow.at<uint8_t>(row, x)) << x;
  }

  // The measured depth has its holes there.
  const cv::Mat measured = model.Apply(seen.depth_mm, shadow, camera, rng);
  int holes_left = 0, holes_right = 0;
  for (int x = left - static_cast<int>(expected_px) + 1; x < left - 1; ++x) {
    holes_left += measured.at<float>(row, x) == 0;
  }
  for (int x = right + 2; x < right + static_cast<int>(expected_px); ++x) {
    holes_right += measured.at<float>(row, x) == 0;
  }
  EXPECT_EQ(holes_left, static_cast<int>(expected_px) - 2);
  EXPECT_EQ(holes_right, 0);
}

TEST(KinectNoiseModel, TheProjectorsFieldOfViewDecidesTheLeftBand) {
  // A wall 1000 mm away, facing the camera: nothing casts a shadow on it,
  // so only the projector's field of view can leave pixels unlit.
  const Camera camera = KinectCamera(320, 240);
  const cv::Mat wall = PlaneDepth(camera, 1000.0, Eigen::Vector3d::UnitZ());
  const double band_px = camera.fx() * 75.0 / 1000.0;
  // A projector of the camera's field of view, shifted by the baseline,
  // misses the columns left of fx b / z.
  const cv::Mat narrow =
      KinectNoiseModel(NoDropout()).ShadowMask(wall, wall, camera);
  for (int y = 0; y < wall.rows; y += 40) {
    for (int x = 0; x < wall.cols; ++x) {
      if (std::abs(x - band_px) < 1.0) continue;  // rounding at the border
      EXPECT_EQ(narrow.at<uint8_t>(y, x) != 0, x < band_px)
          << "row " << y << " column " << x;
    }
  }
  // One that covers the camera's view lights the whole wall.
  KinectNoiseConfig wide = NoDropout();
  wide.projector_covers_view = true;
  EXPECT_EQ(
      cv::countNonZero(KinectNoiseModel(wide).ShadowMask(wall, wall, camera)),
      0);
}

TEST(KinectNoiseModel, RejectsImagesOfTheWrongSize) {
  const KinectNoiseModel model{KinectNoiseConfig()};
  const Camera camera = KinectCamera(160, 120);
  const cv::Mat depth(100, 100, CV_32FC1, cv::Scalar(1000));
  const cv::Mat shadow(100, 100, CV_8UC1, cv::Scalar(0));
  Rng rng(1);
  EXPECT_THROW(model.Apply(depth, shadow, camera, rng), Error);
  EXPECT_THROW(model.ShadowMask(depth, depth, camera), Error);
}

}  // namespace
}  // namespace posesynth

// The renderer's crop against energy's CutOut of the full render: a crop
// window at fractional image points samples what the cut-out's nearest
// pixels show. Here and not in tests/render because CutOut is energy's
// (posesynth/energy/window.h), a module above render.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "../render/test_meshes.h"
#include "posesynth/energy/window.h"
#include "posesynth/render/renderer.h"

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

// The scene of tests/render/renderer_test.cc's CropTest: a sphere and a
// plate, rendered whole.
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

TEST_F(CropTest, FractionalWindowEqualsCutOutOfTheFullRender) {
  RenderWindow window;
  window.x0 = 251.37;
  window.y0 = 178.61;
  window.width = 131.3;
  window.height = 131.3;
  window.output_width = 100;
  window.output_height = 100;
  const RenderOutput crop = renderer_->RenderCrop(camera_, objects_, window);
  const cv::Mat cut_label = CutOut(full_.label, window, 0.0);
  const cv::Mat cut_depth = CutOut(full_.depth_mm, window, 0.0);
  // The cut-out takes the pixel nearest to each sample point, the crop the
  // point itself: labels agree except next to a label boundary, depths agree
  // up to the surface slope times the half-pixel offset.
  int labelled = 0, differs = 0, differs_off_edge = 0;
  std::vector<double> depth_diff_mm;
  for (int row = 0; row < 100; ++row) {
    for (int col = 0; col < 100; ++col) {
      const int label = crop.label.at<uint16_t>(row, col);
      labelled += label != 0;
      if (label == cut_label.at<uint16_t>(row, col)) {
        if (label != 0) {
          depth_diff_mm.push_back(std::abs(crop.depth_mm.at<float>(row, col) -
                                           cut_depth.at<float>(row, col)));
        }
        continue;
      }
      ++differs;
      bool at_edge = false;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int r = std::clamp(row + dr, 0, 99);
          const int c = std::clamp(col + dc, 0, 99);
          at_edge |= cut_label.at<uint16_t>(r, c) != label;
        }
      }
      differs_off_edge += !at_edge;
    }
  }
  EXPECT_GT(labelled, 4000);
  EXPECT_LT(differs, labelled / 20);
  EXPECT_EQ(differs_off_edge, 0);
  std::nth_element(depth_diff_mm.begin(),
                   depth_diff_mm.begin() + depth_diff_mm.size() / 2,
                   depth_diff_mm.end());
  EXPECT_LT(depth_diff_mm[depth_diff_mm.size() / 2], 1.0);
}

}  // namespace
}  // namespace posesynth

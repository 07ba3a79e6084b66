#include "posesynth/energy/window.h"

#include <gtest/gtest.h>

#include <cmath>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

const Camera kCamera(500.0, 520.0, 160.0, 120.0, 320, 240);

TEST(ObjectWindowTest, SquareOfProjectedDiameterCentredOnTheObject) {
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(30, -20, 800));
  const RenderWindow window = ObjectWindow(kCamera, pose, 160.0, 1000);
  const double side_px = 510.0 * 160.0 / 800.0;  // f = (fx + fy) / 2
  EXPECT_DOUBLE_EQ(window.width, side_px);
  EXPECT_DOUBLE_EQ(window.height, side_px);
  // The window covers [x0 - 0.5, x0 - 0.5 + width]: its middle is the
  // projected centre.
  const Eigen::Vector2d centre = kCamera.Project(pose.translation_mm());
  EXPECT_NEAR(window.x0 - 0.5 + 0.5 * window.width, centre.x(), 1e-9);
  EXPECT_NEAR(window.y0 - 0.5 + 0.5 * window.height, centre.y(), 1e-9);
  EXPECT_EQ(window.output_width, std::lround(side_px));
  EXPECT_EQ(window.output_height, std::lround(side_px));
}

TEST(ObjectWindowTest, OutputCappedAtMaximum) {
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 300));
  const RenderWindow window = ObjectWindow(kCamera, pose, 200.0, 100);
  EXPECT_GT(window.width, 100.0);
  EXPECT_EQ(window.output_width, 100);
  EXPECT_EQ(window.output_height, 100);
}

TEST(ObjectWindowTest, PoseBehindTheCameraGivesEmptyWindow) {
  const Pose behind(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -500));
  EXPECT_EQ(ObjectWindow(kCamera, behind, 100.0, 100).output_width, 0);
  EXPECT_THROW(CutOut(cv::Mat::zeros(240, 320, CV_32FC1),
                      ObjectWindow(kCamera, behind, 100.0, 100), 0.0),
               Error);
}

TEST(CutOutTest, SamplesTheImageWhereWindowSamplePixelSays) {
  cv::Mat image(240, 320, CV_32FC1);
  for (int row = 0; row < 240; ++row) {
    for (int col = 0; col < 320; ++col) {
      image.at<float>(row, col) = static_cast<float>(1000 * row + col);
    }
  }
  RenderWindow window;
  window.x0 = 300.0;  // reaches past the right border
  window.y0 = 10.0;
  window.width = 30.0;
  window.height = 30.0;
  window.output_width = 20;  // downsampled by 1.5, no ties in rounding
  window.output_height = 20;
  const cv::Mat cut = CutOut(image, window, -1.0);
  ASSERT_EQ(cut.rows, 20);
  ASSERT_EQ(cut.cols, 20);
  for (int row = 0; row < 20; ++row) {
    for (int col = 0; col < 20; ++col) {
      const cv::Point pixel = WindowSamplePixel(window, col, row);
      // The nearest pixel to x0 - 0.5 + (col + 0.5) * 1.5.
      EXPECT_EQ(pixel.x, std::lround(300.25 + 1.5 * col));
      EXPECT_EQ(pixel.y, std::lround(10.25 + 1.5 * row));
      const float expected = pixel.x < 320 ? image.at<float>(pixel) : -1.0f;
      EXPECT_EQ(cut.at<float>(row, col), expected);
    }
  }
}

}  // namespace
}  // namespace posesynth

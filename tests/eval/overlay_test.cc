#include "posesynth/eval/overlay.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

cv::Mat Disc(cv::Point center, int radius) {
  cv::Mat mask(120, 160, CV_8UC1, cv::Scalar(0));
  cv::circle(mask, center, radius, cv::Scalar(255), cv::FILLED);
  return mask;
}

TEST(OverlayTest, OutlinesTruthInGreenAndEstimateInBlue) {
  const cv::Mat image(120, 160, CV_8UC3, cv::Scalar(50, 60, 70));
  const cv::Mat truth = Disc({50, 60}, 20);
  const cv::Mat estimate = Disc({110, 60}, 20);
  const cv::Mat overlay = DrawPoseOverlay(image, truth, estimate, 1);
  ASSERT_EQ(overlay.size(), image.size());
  ASSERT_EQ(overlay.type(), CV_8UC3);
  // The leftmost pixel of each disc lies on its outline.
  EXPECT_EQ(overlay.at<cv::Vec3b>(60, 30), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(overlay.at<cv::Vec3b>(60, 90), cv::Vec3b(255, 0, 0));
  // Inside, outside and the input image stay untouched.
  EXPECT_EQ(overlay.at<cv::Vec3b>(60, 50), cv::Vec3b(50, 60, 70));
  EXPECT_EQ(overlay.at<cv::Vec3b>(5, 5), cv::Vec3b(50, 60, 70));
  EXPECT_EQ(image.at<cv::Vec3b>(60, 30), cv::Vec3b(50, 60, 70));
  // Every coloured pixel is on a disc's boundary band.
  int green = 0, blue = 0;
  for (int y = 0; y < overlay.rows; ++y) {
    for (int x = 0; x < overlay.cols; ++x) {
      const cv::Vec3b pixel = overlay.at<cv::Vec3b>(y, x);
      if (pixel == cv::Vec3b(0, 255, 0)) {
        ++green;
        EXPECT_NEAR(std::hypot(x - 50, y - 60), 20.0, 1.5);
      } else if (pixel == cv::Vec3b(255, 0, 0)) {
        ++blue;
        EXPECT_NEAR(std::hypot(x - 110, y - 60), 20.0, 1.5);
      }
    }
  }
  EXPECT_GT(green, 100);  // about 2 pi 20 pixels
  EXPECT_GT(blue, 100);
}

TEST(OverlayTest, HolesAreOutlinedAndTheEstimateIsDrawnLast) {
  const cv::Mat image(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat ring = Disc({80, 60}, 30);
  cv::circle(ring, {80, 60}, 10, cv::Scalar(0), cv::FILLED);
  const cv::Mat overlay = DrawPoseOverlay(image, ring, ring, 1);
  EXPECT_EQ(overlay.at<cv::Vec3b>(60, 50), cv::Vec3b(255, 0, 0));  // outside
  EXPECT_EQ(overlay.at<cv::Vec3b>(60, 69), cv::Vec3b(255, 0, 0));  // hole
  EXPECT_EQ(overlay.at<cv::Vec3b>(60, 80), cv::Vec3b(0, 0, 0));
}

TEST(OverlayTest, RejectsMismatchedInput) {
  const cv::Mat image(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_THROW(DrawPoseOverlay(image, cv::Mat(10, 10, CV_8UC1), cv::Mat()),
               Error);
  EXPECT_THROW(
      DrawPoseOverlay(cv::Mat(120, 160, CV_8UC1), Disc({1, 1}, 1), cv::Mat()),
      Error);
  EXPECT_THROW(DrawSilhouettes(image, {}, 0), Error);
  // Empty masks draw nothing.
  const cv::Mat same = DrawPoseOverlay(image, cv::Mat(), cv::Mat());
  EXPECT_EQ(cv::countNonZero(same.reshape(1)), 0);
}

}  // namespace
}  // namespace posesynth

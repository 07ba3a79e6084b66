#include "posesynth/core/camera.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

const Camera kKinect = Camera::FromBop(
    {572.4114, 0.0, 325.2611, 0.0, 573.57043, 242.04899, 0.0, 0.0, 1.0}, 640,
    480);

TEST(CameraTest, ProjectAndBackProjectAreInverse) {
  const Eigen::Vector3d point(-40.0, 25.0, 812.5);
  const Eigen::Vector2d pixel = kKinect.Project(point);
  EXPECT_NEAR(pixel.x(), 572.4114 * -40.0 / 812.5 + 325.2611, 1e-9);
  EXPECT_LT((kKinect.BackProject(pixel, point.z()) - point).norm(), 1e-9);
}

TEST(CameraTest, BackProjectDepthImage) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0));
  depth.at<float>(100, 200) = 1000.0f;
  const cv::Mat points = kKinect.BackProjectDepth(depth);
  const cv::Vec3f p = points.at<cv::Vec3f>(100, 200);
  EXPECT_NEAR(p[0], (200 - 325.2611) / 572.4114 * 1000.0, 1e-3);
  EXPECT_NEAR(p[1], (100 - 242.04899) / 573.57043 * 1000.0, 1e-3);
  EXPECT_EQ(points.at<cv::Vec3f>(0, 0), cv::Vec3f(0, 0, 0));
}

TEST(CameraTest, RejectsWrongDepthSizeAndBadIntrinsics) {
  EXPECT_THROW(kKinect.BackProjectDepth(cv::Mat(240, 320, CV_32FC1)), Error);
  EXPECT_THROW(kKinect.BackProjectDepth(cv::Mat(480, 640, CV_16UC1)), Error);
  EXPECT_THROW(Camera(0.0, 1.0, 0.0, 0.0, 640, 480), Error);
  EXPECT_THROW(Camera(1.0, 1.0, 0.0, 0.0, 0, 480), Error);
}

}  // namespace
}  // namespace posesynth

#include "posesynth/core/camera.h"

#include <cmath>
#include <sstream>

#include "posesynth/core/error.h"

namespace posesynth {

Camera::Camera(double fx, double fy, double cx, double cy, int width,
               int height)
    : fx_(fx), fy_(fy), cx_(cx), cy_(cy), width_(width), height_(height) {
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(cx) || !std::isfinite(cy) ||
      width <= 0 || height <= 0) {
    std::ostringstream message;
    message << "Camera: invalid intrinsics fx=" << fx << " fy=" << fy
            << " cx=" << cx << " cy=" << cy << " size " << width << "x"
            << height;
    throw Error(message.str());
  }
}

Camera Camera::FromBop(const std::array<double, 9>& cam_K, int width,
                       int height) {
  return Camera(cam_K[0], cam_K[4], cam_K[2], cam_K[5], width, height);
}

std::array<double, 9> Camera::BopK() const {
  return {fx_, 0.0, cx_, 0.0, fy_, cy_, 0.0, 0.0, 1.0};
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& point_camera_mm) const {
  return Eigen::Vector2d(fx_ * point_camera_mm.x() / point_camera_mm.z() + cx_,
                         fy_ * point_camera_mm.y() / point_camera_mm.z() + cy_);
}

Eigen::Vector3d Camera::BackProject(const Eigen::Vector2d& pixel,
                                    double depth_mm) const {
  return Eigen::Vector3d((pixel.x() - cx_) / fx_ * depth_mm,
                         (pixel.y() - cy_) / fy_ * depth_mm, depth_mm);
}

cv::Mat Camera::BackProjectDepth(const cv::Mat& depth_mm) const {
  if (depth_mm.type() != CV_32FC1 || depth_mm.cols != width_ ||
      depth_mm.rows != height_) {
    std::ostringstream message;
    message << "Camera::BackProjectDepth: depth image is " << depth_mm.cols
            << "x" << depth_mm.rows << " of type " << depth_mm.type()
            << ", expected CV_32FC1 " << width_ << "x" << height_;
    throw Error(message.str());
  }
  cv::Mat points(height_, width_, CV_32FC3, cv::Scalar::all(0));
  for (int row = 0; row < height_; ++row) {
    const float* depth_row = depth_mm.ptr<float>(row);
    cv::Vec3f* point_row = points.ptr<cv::Vec3f>(row);
    for (int col = 0; col < width_; ++col) {
      const float z = depth_row[col];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      point_row[col] = cv::Vec3f(static_cast<float>((col - cx_) / fx_ * z),
                                 static_cast<float>((row - cy_) / fy_ * z), z);
    }
  }
  return points;
}

}  // namespace posesynth

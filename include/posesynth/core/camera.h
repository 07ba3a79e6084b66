#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>

namespace posesynth {

// A pinhole camera in OpenCV's convention (x right, y down, z forward; the
// BOP convention). A camera point X = (x, y, z) in mm projects to
//   u = fx x / z + cx,   v = fy y / z + cy,
// where pixel (col, row) covers [col - 0.5, col + 0.5] x [row - 0.5, row +
// 0.5], i.e. integer coordinates are pixel centres.
class Camera {
 public:
  Camera() = default;
  // Throws posesynth::Error on non-positive focal lengths or image size.
  Camera(double fx, double fy, double cx, double cy, int width, int height);
  // BOP's cam_K, row-major [fx 0 cx; 0 fy cy; 0 0 1].
  static Camera FromBop(const std::array<double, 9>& cam_K, int width,
                        int height);
  std::array<double, 9> BopK() const;

  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  int width() const { return width_; }
  int height() const { return height_; }

  Eigen::Vector2d Project(const Eigen::Vector3d& point_camera_mm) const;
  // The camera point at pixel (u, v) with z = depth_mm.
  Eigen::Vector3d BackProject(const Eigen::Vector2d& pixel,
                              double depth_mm) const;
  // A CV_32FC3 image of camera points (mm) from a CV_32FC1 depth image in mm;
  // pixels without depth (0 or not finite) get (0, 0, 0). Throws
  // posesynth::Error if the depth image is not CV_32FC1 of this camera's size.
  cv::Mat BackProjectDepth(const cv::Mat& depth_mm) const;

 private:
  double fx_ = 1.0, fy_ = 1.0, cx_ = 0.0, cy_ = 0.0;
  int width_ = 1, height_ = 1;
};

}  // namespace posesynth

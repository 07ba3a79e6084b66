#include "posesynth/energy/window.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "posesynth/core/error.h"

namespace posesynth {

RenderWindow ObjectWindow(const Camera& camera, const Pose& pose,
                          double diameter_mm, int max_output_px) {
  RenderWindow window;
  const Eigen::Vector3d& t = pose.translation_mm();
  if (!(t.z() >= 1.0) || !(diameter_mm > 0.0) || max_output_px <= 0) {
    return window;
  }
  const double focal_px = 0.5 * (camera.fx() + camera.fy());
  const double side_px = focal_px * diameter_mm / t.z();
  const Eigen::Vector2d centre = camera.Project(t);
  window.width = side_px;
  window.height = side_px;
  window.x0 = centre.x() - 0.5 * side_px + 0.5;
  window.y0 = centre.y() - 0.5 * side_px + 0.5;
  const int output_px =
      std::clamp(static_cast<int>(std::lround(side_px)), 1, max_output_px);
  window.output_width = output_px;
  window.output_height = output_px;
  return window;
}

cv::Point WindowSamplePixel(const RenderWindow& window, int out_col,
                            int out_row) {
  const double scale_x = window.width / window.output_width;
  const double scale_y = window.height / window.output_height;
  return cv::Point(
      static_cast<int>(std::floor(window.x0 + (out_col + 0.5) * scale_x)),
      static_cast<int>(std::floor(window.y0 + (out_row + 0.5) * scale_y)));
}

cv::Mat CutOut(const cv::Mat& image, const RenderWindow& window,
               double outside) {
  if (window.output_width <= 0 || window.output_height <= 0) {
    throw Error("CutOut: empty window");
  }
  cv::Mat map_x(window.output_height, window.output_width, CV_32FC1);
  cv::Mat map_y(window.output_height, window.output_width, CV_32FC1);
  for (int row = 0; row < window.output_height; ++row) {
    for (int col = 0; col < window.output_width; ++col) {
      const cv::Point pixel = WindowSamplePixel(window, col, row);
      map_x.at<float>(row, col) = static_cast<float>(pixel.x);
      map_y.at<float>(row, col) = static_cast<float>(pixel.y);
    }
  }
  cv::Mat result;
  cv::remap(image, result, map_x, map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT,
            cv::Scalar::all(outside));
  return result;
}

}  // namespace posesynth

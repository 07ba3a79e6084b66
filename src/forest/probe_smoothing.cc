#include "posesynth/forest/probe_smoothing.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "posesynth/core/error.h"

namespace posesynth {

void ProbeSmoothing::Validate() const {
  if (!std::isfinite(color_sigma_px) || color_sigma_px < 0.0 ||
      color_sigma_px > 10.0) {
    throw Error("probe smoothing: color_sigma_px must lie in [0, 10], not " +
                std::to_string(color_sigma_px));
  }
  if (depth_median_px != 0 && depth_median_px != 3 && depth_median_px != 5) {
    throw Error("probe smoothing: depth_median_px must be 0, 3 or 5, not " +
                std::to_string(depth_median_px));
  }
}

std::string ProbeSmoothing::ToString() const {
  std::ostringstream out;
  out << "probe_color_sigma_px=" << color_sigma_px
      << " probe_depth_median_px=" << depth_median_px;
  return out.str();
}

cv::Mat SmoothProbeColor(const cv::Mat& bgr, const ProbeSmoothing& smoothing) {
  if (smoothing.color_sigma_px <= 0.0) return bgr;
  cv::Mat blurred;
  cv::GaussianBlur(bgr, blurred, cv::Size(0, 0), smoothing.color_sigma_px,
                   smoothing.color_sigma_px, cv::BORDER_REPLICATE);
  return blurred;
}

cv::Mat SmoothProbeDepthMm(const cv::Mat& depth_mm,
                           const ProbeSmoothing& smoothing) {
  if (smoothing.depth_median_px == 0) return depth_mm;
  // medianBlur wants finite values: holes become 0 first.
  cv::Mat holes_zero(depth_mm.size(), CV_32FC1);
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* raw = depth_mm.ptr<float>(y);
    float* out = holes_zero.ptr<float>(y);
    for (int x = 0; x < depth_mm.cols; ++x) {
      out[x] = (std::isfinite(raw[x]) && raw[x] > 0.0f) ? raw[x] : 0.0f;
    }
  }
  cv::Mat median;
  cv::medianBlur(holes_zero, median, smoothing.depth_median_px);
  for (int y = 0; y < median.rows; ++y) {
    const float* raw = holes_zero.ptr<float>(y);
    float* out = median.ptr<float>(y);
    for (int x = 0; x < median.cols; ++x) {
      if (raw[x] > 0.0f && out[x] <= 0.0f) {
        out[x] = raw[x];  // mostly holes around: the pixel's own depth
      }
    }
  }
  return median;
}

}  // namespace posesynth

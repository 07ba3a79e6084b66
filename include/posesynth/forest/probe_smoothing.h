#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace posesynth {

// Filters of the images the forest's features probe (posesynth's addition:
// Brachmann et al. 2014, Sec. 3.1, probe single pixels). A probe reads one
// pixel, so sensor noise (the colour noise and Kinect depth model of the
// generator) changes a response from one pixel to the next: neighbouring
// pixels take different branches and land in leaves of unrelated
// coordinates, and the coordinate images speckle. Probing filtered images
// makes a response the average of a small patch. Training and prediction
// must filter alike: the forest file records the filters, and
// Forest::Predict applies them.
struct ProbeSmoothing {
  // Gaussian blur of the colour image, sigma in pixels; 0: none.
  double color_sigma_px = 0.0;
  // Median of the depth image over a window of this many pixels a side (3
  // or 5; 0: none), holes counting as depth 0: it removes the noise of
  // single pixels and fills the holes (Kinect dropouts) that have depth on
  // most of their window, which probes would otherwise read as background
  // 10 m away. A pixel with depth keeps its own where the median is 0.
  int depth_median_px = 0;

  // Throws posesynth::Error naming the value out of range.
  void Validate() const;
  // "probe_color_sigma_px=2 probe_depth_median_px=5".
  std::string ToString() const;
  bool operator==(const ProbeSmoothing& other) const {
    return color_sigma_px == other.color_sigma_px &&
           depth_median_px == other.depth_median_px;
  }
  bool operator!=(const ProbeSmoothing& other) const {
    return !(*this == other);
  }
};

// The colour image the probes read: bgr (CV_8UC3) blurred, or bgr itself.
cv::Mat SmoothProbeColor(const cv::Mat& bgr, const ProbeSmoothing& smoothing);
// The depth image the probes read: depth_mm (CV_32FC1, mm, 0 or not finite
// = no depth) median-filtered as above (0 = no depth), or depth_mm itself.
cv::Mat SmoothProbeDepthMm(const cv::Mat& depth_mm,
                           const ProbeSmoothing& smoothing);

}  // namespace posesynth

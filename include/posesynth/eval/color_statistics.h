#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

namespace posesynth {

// Colour statistics of the pixels of an object inside its masks, over one
// or more images: how far a generator's images are from a camera's (issue:
// synthetic training that transfers to real images). Accumulates sums, so
// images add up pixel-weighted.
class ColorStatistics {
 public:
  // Adds the pixels of bgr (CV_8UC3) where mask (CV_8UC1, same size) is
  // non-zero. Throws posesynth::Error on other types or sizes.
  void Add(const cv::Mat& bgr, const cv::Mat& mask);

  int64_t pixels() const { return pixels_; }
  // Per channel, in R, G, B order, 0..255: the mean and the standard
  // deviation over the pixels.
  Eigen::Vector3d MeanRgb() const;
  Eigen::Vector3d StdRgb() const;
  // HSV saturation (max - min) / max and value max / 255, each in [0, 1],
  // averaged over the pixels (a black pixel has saturation 0).
  double MeanSaturation() const;
  double MeanValue() const;
  // The texture the forest's colour features see: |c(p) - c(p + (d, 0))|,
  // averaged over the channels and the pairs of pixels d =
  // kPairDistancePx apart that both lie inside the mask.
  double MeanPairDifference() const;
  static constexpr int kPairDistancePx = 4;
  // "pixels=N mean_rgb=(r, g, b) std_rgb=(...) saturation=s value=v
  // pair_difference=d".
  std::string ToString() const;

 private:
  int64_t pixels_ = 0;
  Eigen::Vector3d sum_rgb_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_sq_rgb_ = Eigen::Vector3d::Zero();
  double sum_saturation_ = 0.0;
  double sum_value_ = 0.0;
  int64_t pairs_ = 0;
  double sum_pair_difference_ = 0.0;
};

}  // namespace posesynth

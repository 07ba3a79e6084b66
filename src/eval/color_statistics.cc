#include "posesynth/eval/color_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "posesynth/core/error.h"

namespace posesynth {

void ColorStatistics::Add(const cv::Mat& bgr, const cv::Mat& mask) {
  if (bgr.type() != CV_8UC3 || mask.type() != CV_8UC1 ||
      bgr.size() != mask.size()) {
    throw Error(
        "ColorStatistics: needs a CV_8UC3 image and a CV_8UC1 mask of the "
        "same size");
  }
  for (int row = 0; row < bgr.rows; ++row) {
    const uint8_t* pixel = bgr.ptr<uint8_t>(row);
    const uint8_t* inside = mask.ptr<uint8_t>(row);
    for (int col = 0; col < bgr.cols; ++col, pixel += 3) {
      if (inside[col] == 0) continue;
      const Eigen::Vector3d rgb(pixel[2], pixel[1], pixel[0]);
      sum_rgb_ += rgb;
      sum_sq_rgb_ += rgb.cwiseProduct(rgb);
      const double max = rgb.maxCoeff();
      sum_saturation_ += max > 0 ? (max - rgb.minCoeff()) / max : 0.0;
      sum_value_ += max / 255.0;
      ++pixels_;
      if (col + kPairDistancePx < bgr.cols && inside[col + kPairDistancePx]) {
        const uint8_t* other = pixel + 3 * kPairDistancePx;
        sum_pair_difference_ +=
            (std::abs(pixel[0] - other[0]) + std::abs(pixel[1] - other[1]) +
             std::abs(pixel[2] - other[2])) /
            3.0;
        ++pairs_;
      }
    }
  }
}

Eigen::Vector3d ColorStatistics::MeanRgb() const {
  return pixels_ ? Eigen::Vector3d(sum_rgb_ / pixels_)
                 : Eigen::Vector3d::Zero();
}

Eigen::Vector3d ColorStatistics::StdRgb() const {
  if (pixels_ == 0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d mean = MeanRgb();
  const Eigen::Vector3d variance =
      sum_sq_rgb_ / pixels_ - mean.cwiseProduct(mean);
  return variance.cwiseMax(0.0).cwiseSqrt();
}

double ColorStatistics::MeanSaturation() const {
  return pixels_ ? sum_saturation_ / pixels_ : 0.0;
}

double ColorStatistics::MeanValue() const {
  return pixels_ ? sum_value_ / pixels_ : 0.0;
}

double ColorStatistics::MeanPairDifference() const {
  return pairs_ ? sum_pair_difference_ / pairs_ : 0.0;
}

std::string ColorStatistics::ToString() const {
  const Eigen::Vector3d mean = MeanRgb();
  const Eigen::Vector3d spread = StdRgb();
  char text[200];
  std::snprintf(text, sizeof(text),
                "pixels=%lld mean_rgb=(%.1f, %.1f, %.1f) std_rgb=(%.1f, "
                "%.1f, %.1f) saturation=%.3f value=%.3f pair_difference=%.1f",
                static_cast<long long>(pixels_), mean[0], mean[1], mean[2],
                spread[0], spread[1], spread[2], MeanSaturation(), MeanValue(),
                MeanPairDifference());
  return text;
}

}  // namespace posesynth

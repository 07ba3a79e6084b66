#include "posesynth/forest/pixel_feature.h"

#include <cmath>

#include "posesynth/core/error.h"

namespace posesynth {

FeatureImage::FeatureImage(const cv::Mat& bgr, const cv::Mat& depth_mm)
    : bgr_(bgr), depth_mm_(depth_mm) {
  if (bgr.type() != CV_8UC3) {
    throw Error("forest feature image: colour must be CV_8UC3 (BGR)");
  }
  if (depth_mm.type() != CV_32FC1) {
    throw Error("forest feature image: depth must be CV_32FC1 in mm");
  }
  if (bgr.size() != depth_mm.size() || bgr.empty()) {
    throw Error(
        "forest feature image: colour and depth must be non-empty and of the "
        "same size");
  }
  width_ = bgr.cols;
  height_ = bgr.rows;
}

bool FeatureImage::HasDepth(int x, int y) const {
  const float depth = depth_row(y)[x];
  return std::isfinite(depth) && depth > 0.0f;
}

float FeatureImage::ProbeDepthMm(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return kBackgroundDepthMm;
  const float depth = depth_row(y)[x];
  return (std::isfinite(depth) && depth > 0.0f) ? depth : kBackgroundDepthMm;
}

float FeatureImage::ProbeColor(int x, int y, int channel) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0.0f;
  return bgr_.ptr<uint8_t>(y)[3 * x + channel];
}

PixelPairFeature PixelPairFeature::Random(double max_offset_pxm, Rng* rng) {
  PixelPairFeature feature;
  feature.type = rng->UniformInt(0, 1) == 0 ? Type::kDepth : Type::kColor;
  feature.channel1 = static_cast<uint8_t>(rng->UniformInt(0, 2));
  feature.channel2 = static_cast<uint8_t>(rng->UniformInt(0, 2));
  for (int i = 0; i < 2; ++i) {
    feature.offset1_pxm[i] =
        static_cast<float>(rng->Uniform(-max_offset_pxm, max_offset_pxm));
    feature.offset2_pxm[i] =
        static_cast<float>(rng->Uniform(-max_offset_pxm, max_offset_pxm));
  }
  return feature;
}

float PixelPairFeature::Response(const FeatureImage& image, int x, int y,
                                 float depth_mm) const {
  // d / D(p) with D in metres: the probe offset in pixels.
  const float inverse_depth_m = 1000.0f / depth_mm;
  const int x1 =
      x + static_cast<int>(std::floor(offset1_pxm[0] * inverse_depth_m + 0.5f));
  const int y1 =
      y + static_cast<int>(std::floor(offset1_pxm[1] * inverse_depth_m + 0.5f));
  const int x2 =
      x + static_cast<int>(std::floor(offset2_pxm[0] * inverse_depth_m + 0.5f));
  const int y2 =
      y + static_cast<int>(std::floor(offset2_pxm[1] * inverse_depth_m + 0.5f));
  if (type == Type::kDepth) {
    return image.ProbeDepthMm(x1, y1) - image.ProbeDepthMm(x2, y2);
  }
  return image.ProbeColor(x1, y1, channel1) -
         image.ProbeColor(x2, y2, channel2);
}

}  // namespace posesynth

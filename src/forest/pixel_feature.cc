#include "posesynth/forest/pixel_feature.h"

#include <cmath>

#include "posesynth/core/error.h"

namespace posesynth {

FeatureImage::FeatureImage(const cv::Mat& bgr, const cv::Mat& depth_mm,
                           const ProbeSmoothing& smoothing)
    : smoothing_(smoothing) {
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
  smoothing.Validate();
  bgr_ = SmoothProbeColor(bgr, smoothing);
  depth_mm_ = SmoothProbeDepthMm(depth_mm, smoothing);
  if (depth_mm_.data != depth_mm.data) {
    has_depth_.create(depth_mm.size(), CV_8UC1);
    for (int y = 0; y < depth_mm.rows; ++y) {
      const float* raw = depth_mm.ptr<float>(y);
      uint8_t* out = has_depth_.ptr<uint8_t>(y);
      for (int x = 0; x < depth_mm.cols; ++x) {
        out[x] = std::isfinite(raw[x]) && raw[x] > 0.0f;
      }
    }
  }
  width_ = bgr.cols;
  height_ = bgr.rows;
}

bool FeatureImage::HasDepth(int x, int y) const {
  if (!has_depth_.empty()) return has_depth_.ptr<uint8_t>(y)[x] != 0;
  const float depth = depth_row(y)[x];
  return std::isfinite(depth) && depth > 0.0f;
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

}  // namespace posesynth

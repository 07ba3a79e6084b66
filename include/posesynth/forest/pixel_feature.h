#pragma once

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

#include "posesynth/core/rng.h"
#include "posesynth/forest/probe_smoothing.h"

namespace posesynth {

// Depth read by probes that leave the image or hit a pixel without depth:
// Brachmann et al. 2014 (Sec. 3.1, following Shotton et al. 2011) treat such
// probes as background far behind every object; 10 m is the renderer's far
// plane.
inline constexpr float kBackgroundDepthMm = 10000.0f;

// An RGB-D image as the forest's features read it: colour CV_8UC3 (BGR) and
// depth CV_32FC1 in mm (0 or not finite = no depth), of the same size,
// filtered by `smoothing` (ProbeSmoothing; none by default) for the probes.
// The pixels with depth (HasDepth) are those of the unfiltered depth image,
// even where the filter fills a hole.
class FeatureImage {
 public:
  FeatureImage() = default;
  // Throws posesynth::Error when the types or sizes are wrong or the
  // smoothing is out of range.
  FeatureImage(const cv::Mat& bgr, const cv::Mat& depth_mm,
               const ProbeSmoothing& smoothing = ProbeSmoothing());

  int width() const { return width_; }
  int height() const { return height_; }
  // The depth a feature probe reads at (x, y): the measured depth in mm, or
  // kBackgroundDepthMm outside the image and where nothing was measured.
  float ProbeDepthMm(int x, int y) const {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) {
      return kBackgroundDepthMm;
    }
    const float depth = depth_row(y)[x];
    return (std::isfinite(depth) && depth > 0.0f) ? depth : kBackgroundDepthMm;
  }
  // The colour a probe reads: channel c (0 = B, 1 = G, 2 = R) in [0, 255],
  // or 0 (black) outside the image.
  float ProbeColor(int x, int y, int channel) const {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0.0f;
    return bgr_.ptr<uint8_t>(y)[3 * x + channel];
  }
  // The (filtered) depth of pixel (x, y) itself, D(p) of the features; 0
  // or not finite when it has none (x, y inside).
  float DepthMm(int x, int y) const { return depth_row(y)[x]; }
  // Whether the unfiltered depth image has depth at (x, y) (x, y inside).
  bool HasDepth(int x, int y) const;

  const ProbeSmoothing& smoothing() const { return smoothing_; }

 private:
  const float* depth_row(int y) const { return depth_mm_.ptr<float>(y); }

  cv::Mat bgr_;
  cv::Mat depth_mm_;
  // CV_8UC1, 1 where the unfiltered depth has depth; only when the depth is
  // filtered (else HasDepth reads depth_mm_).
  cv::Mat has_depth_;
  ProbeSmoothing smoothing_;
  int width_ = 0;
  int height_ = 0;
};

// A depth-normalised pixel-pair test of Brachmann et al. 2014, Sec. 3.1. With
// D(p) the depth of pixel p in metres and offsets d1, d2 in pixel * metre,
// the probes are q_i = p + d_i / D(p) (rounded to the nearest pixel), so a
// probe lands on the same surface point whatever the distance, and
//   depth:  f(p) = D(q1) - D(q2)            (mm)
//   colour: f(p) = c1(q1) - c2(q2)          (channels c1, c2 of BGR, 0..255).
// A pixel goes to the left child when f(p) < threshold.
struct PixelPairFeature {
  enum class Type : uint8_t { kDepth = 0, kColor = 1 };
  Type type = Type::kDepth;
  uint8_t channel1 = 0;
  uint8_t channel2 = 0;
  float offset1_pxm[2] = {0.0f, 0.0f};  // (x, y)
  float offset2_pxm[2] = {0.0f, 0.0f};

  // Draws a feature: the type with probability 1/2, channels uniform, each
  // offset coordinate uniform in [-max_offset_pxm, max_offset_pxm].
  static PixelPairFeature Random(double max_offset_pxm, Rng* rng);

  // f(p) at pixel (x, y), whose depth depth_mm must be positive. Inline:
  // the forest's training and prediction evaluate it billions of times.
  float Response(const FeatureImage& image, int x, int y,
                 float depth_mm) const {
    // d / D(p) with D in metres: the probe offset in pixels.
    const float inverse_depth_m = 1000.0f / depth_mm;
    const int x1 = x + static_cast<int>(
                           std::floor(offset1_pxm[0] * inverse_depth_m + 0.5f));
    const int y1 = y + static_cast<int>(
                           std::floor(offset1_pxm[1] * inverse_depth_m + 0.5f));
    const int x2 = x + static_cast<int>(
                           std::floor(offset2_pxm[0] * inverse_depth_m + 0.5f));
    const int y2 = y + static_cast<int>(
                           std::floor(offset2_pxm[1] * inverse_depth_m + 0.5f));
    if (type == Type::kDepth) {
      return image.ProbeDepthMm(x1, y1) - image.ProbeDepthMm(x2, y2);
    }
    return image.ProbeColor(x1, y1, channel1) -
           image.ProbeColor(x2, y2, channel2);
  }
};

}  // namespace posesynth

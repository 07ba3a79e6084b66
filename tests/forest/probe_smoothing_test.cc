#include "posesynth/forest/probe_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "posesynth/core/error.h"
#include "posesynth/forest/pixel_feature.h"

namespace posesynth {
namespace {

constexpr float kPlaneMm = 800.0f;

ProbeSmoothing Smoothing(double color_sigma_px, int depth_median_px) {
  ProbeSmoothing smoothing;
  smoothing.color_sigma_px = color_sigma_px;
  smoothing.depth_median_px = depth_median_px;
  return smoothing;
}

TEST(ProbeSmoothingTest, OffLeavesTheImagesAsTheyAre) {
  const cv::Mat bgr(20, 30, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat depth(20, 30, CV_32FC1, cv::Scalar(kPlaneMm));
  EXPECT_EQ(SmoothProbeColor(bgr, ProbeSmoothing()).data, bgr.data);
  EXPECT_EQ(SmoothProbeDepthMm(depth, ProbeSmoothing()).data, depth.data);
}

// A single noisy pixel of +90 on a flat grey image: a probe reading it
// unfiltered differs from its neighbour by 90; the Gaussian of sigma 2 px
// spreads the spike over about 2 pi sigma^2 = 25 pixels, so the peak keeps
// about 90 / 25 = 3.6 grey levels (4 after rounding).
TEST(ProbeSmoothingTest, ColourBlurAttenuatesASinglePixelSpike) {
  cv::Mat bgr(21, 21, CV_8UC3, cv::Scalar(100, 100, 100));
  bgr.at<cv::Vec3b>(10, 10) = cv::Vec3b(190, 190, 190);
  PixelPairFeature feature;
  feature.type = PixelPairFeature::Type::kColor;
  feature.offset2_pxm[0] = 1.0f * kPlaneMm / 1000.0f;  // one pixel right
  const cv::Mat depth(21, 21, CV_32FC1, cv::Scalar(kPlaneMm));
  const FeatureImage raw(bgr, depth);
  EXPECT_EQ(feature.Response(raw, 10, 10, kPlaneMm), 90.0f);
  const FeatureImage blurred(bgr, depth, Smoothing(2.0, 0));
  EXPECT_LE(std::abs(feature.Response(blurred, 10, 10, kPlaneMm)), 2.0f);
  EXPECT_NEAR(blurred.ProbeColor(10, 10, 0), 104.0f, 1.0f);
  EXPECT_EQ(blurred.ProbeColor(0, 0, 2), 100.0f);
}

TEST(ProbeSmoothingTest, DepthMedianRemovesSpikesFillsHolesAndKeepsEdges) {
  // A plane at 800 mm whose right half steps to 900 mm, a spike of +40 mm,
  // a hole (0), a NaN, and a pixel with depth inside a block of holes.
  cv::Mat depth(20, 20, CV_32FC1, cv::Scalar(kPlaneMm));
  depth.colRange(10, 20).setTo(900.0f);
  depth.at<float>(5, 4) = kPlaneMm + 40.0f;
  depth.at<float>(12, 4) = 0.0f;
  depth.at<float>(14, 4) = std::numeric_limits<float>::quiet_NaN();
  depth(cv::Rect(14, 14, 5, 5)).setTo(0.0f);
  depth.at<float>(16, 16) = 905.0f;
  const cv::Mat filtered = SmoothProbeDepthMm(depth, Smoothing(0.0, 3));
  EXPECT_EQ(filtered.at<float>(5, 4), kPlaneMm);
  // Single holes amid depth are filled; a block of holes keeps its inside.
  EXPECT_EQ(filtered.at<float>(12, 4), kPlaneMm);
  EXPECT_EQ(filtered.at<float>(14, 4), kPlaneMm);
  EXPECT_EQ(filtered.at<float>(15, 15), 0.0f);
  EXPECT_EQ(filtered.at<float>(16, 16), 905.0f);
  // The median keeps the step: each side of it keeps its depth.
  for (int y = 0; y < 10; ++y) {
    EXPECT_EQ(filtered.at<float>(y, 9), kPlaneMm);
    EXPECT_EQ(filtered.at<float>(y, 10), 900.0f);
  }
  // The pixels with depth are those of the unfiltered image, but the
  // probes read the filled holes.
  const FeatureImage raw(cv::Mat(20, 20, CV_8UC3, cv::Scalar(0, 0, 0)), depth);
  const FeatureImage smoothed(cv::Mat(20, 20, CV_8UC3, cv::Scalar(0, 0, 0)),
                              depth, Smoothing(0.0, 5));
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      EXPECT_EQ(smoothed.HasDepth(x, y), raw.HasDepth(x, y)) << x << "," << y;
    }
  }
  EXPECT_EQ(raw.ProbeDepthMm(4, 12), kBackgroundDepthMm);
  EXPECT_EQ(smoothed.ProbeDepthMm(4, 12), kPlaneMm);
  EXPECT_FALSE(smoothed.HasDepth(4, 12));
  EXPECT_EQ(smoothed.ProbeDepthMm(15, 15), kBackgroundDepthMm);
  EXPECT_EQ(smoothed.smoothing(), Smoothing(0.0, 5));
}

TEST(ProbeSmoothingTest, RejectsValuesOutOfRange) {
  EXPECT_NO_THROW(Smoothing(0.0, 0).Validate());
  EXPECT_NO_THROW(Smoothing(2.5, 3).Validate());
  EXPECT_NO_THROW(Smoothing(10.0, 5).Validate());
  EXPECT_THROW(Smoothing(-1.0, 0).Validate(), Error);
  EXPECT_THROW(Smoothing(11.0, 0).Validate(), Error);
  EXPECT_THROW(
      Smoothing(std::numeric_limits<double>::quiet_NaN(), 0).Validate(), Error);
  EXPECT_THROW(Smoothing(0.0, 4).Validate(), Error);
  EXPECT_THROW(Smoothing(0.0, 7).Validate(), Error);
  EXPECT_THROW(FeatureImage(cv::Mat(4, 4, CV_8UC3), cv::Mat(4, 4, CV_32FC1),
                            Smoothing(0.0, 2)),
               Error);
  EXPECT_EQ(Smoothing(1.5, 3).ToString(),
            "probe_color_sigma_px=1.5 probe_depth_median_px=3");
}

}  // namespace
}  // namespace posesynth

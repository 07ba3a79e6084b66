#include "posesynth/forest/pixel_feature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

constexpr float kFocalPx = 500.0f;
constexpr int kWidth = 400;
constexpr int kHeight = 300;
constexpr int kCx = 200;
constexpr int kCy = 150;

// A relief surface seen at distance z0_mm: pixel (u, v) shows the surface
// point at lateral position X = (u - cx) z0 / f, Y = (v - cy) z0 / f (so the
// surface covers the same metric area at any distance) with depth
// z0 + h(X, Y), h = 30 mm on a checkerboard of 80 mm squares, and a colour
// pattern of 50 mm squares.
FeatureImage MakeSurface(float z0_mm) {
  cv::Mat bgr(kHeight, kWidth, CV_8UC3);
  cv::Mat depth(kHeight, kWidth, CV_32FC1);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const float x_mm = (u - kCx) * z0_mm / kFocalPx;
      const float y_mm = (v - kCy) * z0_mm / kFocalPx;
      const int rx = static_cast<int>(std::floor(x_mm / 80.0f));
      const int ry = static_cast<int>(std::floor(y_mm / 80.0f));
      depth.at<float>(v, u) = z0_mm + (((rx + ry) % 2 != 0) ? 30.0f : 0.0f);
      const int cx = static_cast<int>(std::floor(x_mm / 50.0f));
      const int cy = static_cast<int>(std::floor(y_mm / 50.0f));
      const int k = ((cx * 3 + cy * 5) % 7 + 7) % 7;
      bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uint8_t>(30 * k),
                                          static_cast<uint8_t>(200 - 20 * k),
                                          static_cast<uint8_t>((k * 97) % 256));
    }
  }
  return FeatureImage(bgr, depth);
}

// Pixels at both distances that show the same surface point on the base
// plane (h = 0): metric X = 2 i mm is pixel cx + i at 1 m and cx + 2 i at
// 0.5 m.
struct PixelPair {
  int near_x, near_y, far_x, far_y;
};

std::vector<PixelPair> SamePointPixels(const FeatureImage& near_image) {
  std::vector<PixelPair> pairs;
  for (int j = -40; j <= 40; j += 8) {
    for (int i = -40; i <= 40; i += 8) {
      const PixelPair pair{kCx + 2 * i, kCy + 2 * j, kCx + i, kCy + j};
      if (near_image.DepthMm(pair.near_x, pair.near_y) == 500.0f) {
        pairs.push_back(pair);
      }
    }
  }
  return pairs;
}

TEST(PixelFeatureTest, SameSurfaceAtHalfAndOneMetreGivesSameResponse) {
  const FeatureImage near_image = MakeSurface(500.0f);
  const FeatureImage far_image = MakeSurface(1000.0f);
  const std::vector<PixelPair> pairs = SamePointPixels(near_image);
  ASSERT_GT(pairs.size(), 20u);
  Rng rng(7);
  int nonzero = 0, compared = 0;
  for (int f = 0; f < 200; ++f) {
    PixelPairFeature feature = PixelPairFeature::Random(20.0, &rng);
    // Whole pixel*metre offsets: d px at 1 m and 2 d px at 0.5 m, both exact,
    // so the probes hit exactly the same surface points.
    for (int i = 0; i < 2; ++i) {
      feature.offset1_pxm[i] = std::round(feature.offset1_pxm[i]);
      feature.offset2_pxm[i] = std::round(feature.offset2_pxm[i]);
    }
    for (const PixelPair& pair : pairs) {
      const float near_response =
          feature.Response(near_image, pair.near_x, pair.near_y, 500.0f);
      const float far_response =
          feature.Response(far_image, pair.far_x, pair.far_y,
                           far_image.DepthMm(pair.far_x, pair.far_y));
      ASSERT_EQ(near_response, far_response) << "feature " << f;
      nonzero += near_response != 0.0f;
      ++compared;
    }
  }
  // The surface has relief and texture, so the test compares real responses.
  EXPECT_GT(nonzero, compared / 4);
}

TEST(PixelFeatureTest, ArbitraryOffsetsAgreeUpToPixelRounding) {
  const FeatureImage near_image = MakeSurface(500.0f);
  const FeatureImage far_image = MakeSurface(1000.0f);
  const std::vector<PixelPair> pairs = SamePointPixels(near_image);
  Rng rng(8);
  int equal = 0, compared = 0;
  for (int f = 0; f < 200; ++f) {
    const PixelPairFeature feature = PixelPairFeature::Random(20.0, &rng);
    for (const PixelPair& pair : pairs) {
      equal += feature.Response(near_image, pair.near_x, pair.near_y, 500.0f) ==
               feature.Response(far_image, pair.far_x, pair.far_y, 1000.0f);
      ++compared;
    }
  }
  // Rounding to pixels moves a probe by up to 1 mm on the surface at 1 m
  // (0.5 px of 2 mm); with 50 mm colour and 80 mm relief squares that crosses
  // an edge for at most about 2 probes x 2 axes x 1/50 = 8% of responses.
  EXPECT_GT(equal, 0.85 * compared);
}

TEST(PixelFeatureTest, ProbesOutsideTheImageReadBackground) {
  cv::Mat bgr(10, 10, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat depth(10, 10, CV_32FC1, cv::Scalar(1000.0f));
  const FeatureImage image(bgr, depth);
  PixelPairFeature feature;
  feature.type = PixelPairFeature::Type::kDepth;
  feature.offset1_pxm[0] = 100.0f;  // 100 px to the right at 1 m
  EXPECT_EQ(feature.Response(image, 5, 5, 1000.0f),
            kBackgroundDepthMm - 1000.0f);
  feature.offset1_pxm[0] = -4.0f;  // 4 px to the left: still inside
  EXPECT_EQ(feature.Response(image, 5, 5, 1000.0f), 0.0f);
  feature.offset1_pxm[0] = 0.0f;
  feature.offset1_pxm[1] = -6.0f;  // above the top row
  EXPECT_EQ(feature.Response(image, 5, 5, 1000.0f),
            kBackgroundDepthMm - 1000.0f);

  feature.type = PixelPairFeature::Type::kColor;
  feature.channel1 = 0;
  feature.channel2 = 2;
  feature.offset1_pxm[1] = 0.0f;
  EXPECT_EQ(feature.Response(image, 5, 5, 1000.0f), 10.0f - 30.0f);
  feature.offset1_pxm[0] = 20.0f;  // outside: black
  EXPECT_EQ(feature.Response(image, 5, 5, 1000.0f), 0.0f - 30.0f);
  EXPECT_EQ(image.ProbeColor(-1, 0, 1), 0.0f);
  EXPECT_EQ(image.ProbeDepthMm(0, 10), kBackgroundDepthMm);
}

TEST(PixelFeatureTest, ProbesWithoutDepthReadBackground) {
  cv::Mat bgr(10, 10, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat depth(10, 10, CV_32FC1, cv::Scalar(800.0f));
  depth.at<float>(5, 7) = 0.0f;
  depth.at<float>(5, 8) = std::numeric_limits<float>::quiet_NaN();
  bgr.at<cv::Vec3b>(5, 7) = cv::Vec3b(50, 60, 70);
  const FeatureImage image(bgr, depth);
  EXPECT_FALSE(image.HasDepth(7, 5));
  EXPECT_FALSE(image.HasDepth(8, 5));
  EXPECT_TRUE(image.HasDepth(6, 5));

  PixelPairFeature feature;
  feature.type = PixelPairFeature::Type::kDepth;
  feature.offset1_pxm[0] = 1.6f;  // 2 px right at 0.8 m: the hole
  EXPECT_EQ(feature.Response(image, 5, 5, 800.0f), kBackgroundDepthMm - 800.0f);
  feature.offset1_pxm[0] = 2.4f;  // 3 px right: the NaN
  EXPECT_EQ(feature.Response(image, 5, 5, 800.0f), kBackgroundDepthMm - 800.0f);
  // Colour is measured without depth and is read as it is.
  feature.type = PixelPairFeature::Type::kColor;
  feature.offset1_pxm[0] = 1.6f;
  feature.channel1 = 1;
  feature.channel2 = 1;
  EXPECT_EQ(feature.Response(image, 5, 5, 800.0f), 60.0f - 20.0f);
}

TEST(PixelFeatureTest, RandomFeaturesStayWithinTheirRange) {
  Rng rng(3);
  int num_depth = 0;
  for (int i = 0; i < 1000; ++i) {
    const PixelPairFeature feature = PixelPairFeature::Random(12.0, &rng);
    num_depth += feature.type == PixelPairFeature::Type::kDepth;
    for (int a = 0; a < 2; ++a) {
      EXPECT_LE(std::abs(feature.offset1_pxm[a]), 12.0f);
      EXPECT_LE(std::abs(feature.offset2_pxm[a]), 12.0f);
    }
    EXPECT_LE(feature.channel1, 2);
    EXPECT_LE(feature.channel2, 2);
  }
  EXPECT_GT(num_depth, 400);
  EXPECT_LT(num_depth, 600);
}

TEST(PixelFeatureTest, RejectsImagesOfWrongTypeOrSize) {
  EXPECT_THROW(FeatureImage(cv::Mat(4, 4, CV_8UC1), cv::Mat(4, 4, CV_32FC1)),
               Error);
  EXPECT_THROW(FeatureImage(cv::Mat(4, 4, CV_8UC3), cv::Mat(4, 4, CV_16UC1)),
               Error);
  EXPECT_THROW(FeatureImage(cv::Mat(4, 4, CV_8UC3), cv::Mat(4, 5, CV_32FC1)),
               Error);
}

}  // namespace
}  // namespace posesynth

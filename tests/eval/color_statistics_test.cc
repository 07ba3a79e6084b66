#include "posesynth/eval/color_statistics.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TEST(ColorStatisticsTest, MeasuresOnlyThePixelsInsideTheMask) {
  // Left half pure red (BGR 0, 0, 200), right half grey 100; the mask
  // covers the left half and one column of the right.
  cv::Mat bgr(4, 10, CV_8UC3, cv::Scalar(100, 100, 100));
  bgr.colRange(0, 5).setTo(cv::Scalar(0, 0, 200));
  cv::Mat mask = cv::Mat::zeros(4, 10, CV_8UC1);
  mask.colRange(0, 6).setTo(255);
  ColorStatistics statistics;
  statistics.Add(bgr, mask);
  EXPECT_EQ(statistics.pixels(), 24);
  const Eigen::Vector3d mean = statistics.MeanRgb();
  EXPECT_NEAR(mean[0], (5 * 200.0 + 100.0) / 6, 1e-9);  // R
  EXPECT_NEAR(mean[1], 100.0 / 6, 1e-9);                // G
  EXPECT_NEAR(mean[2], 100.0 / 6, 1e-9);                // B
  // Red has saturation 1, grey 0; value 200/255 and 100/255.
  EXPECT_NEAR(statistics.MeanSaturation(), 5.0 / 6, 1e-9);
  EXPECT_NEAR(statistics.MeanValue(), (5 * 200.0 + 100.0) / (6 * 255.0), 1e-9);
  // Std of G over {0 x5, 100}: sqrt(E[g^2] - E[g]^2).
  EXPECT_NEAR(statistics.StdRgb()[1],
              std::sqrt(10000.0 / 6 - (100.0 / 6) * (100.0 / 6)), 1e-9);
  // Pairs 4 px apart inside the mask: columns (0,4) and (1,5) per row; the
  // pair (1,5) crosses from red to grey: (|0-100| + |0-100| + |200-100|)/3.
  EXPECT_NEAR(statistics.MeanPairDifference(), 100.0 / 2, 1e-9);
}

TEST(ColorStatisticsTest, ImagesAddUpPixelWeighted) {
  const cv::Mat dark(2, 2, CV_8UC3, cv::Scalar(10, 10, 10));
  const cv::Mat bright(2, 6, CV_8UC3, cv::Scalar(50, 50, 50));
  ColorStatistics statistics;
  statistics.Add(dark, cv::Mat(2, 2, CV_8UC1, cv::Scalar(1)));
  statistics.Add(bright, cv::Mat(2, 6, CV_8UC1, cv::Scalar(1)));
  EXPECT_EQ(statistics.pixels(), 16);
  EXPECT_NEAR(statistics.MeanRgb()[0], (4 * 10.0 + 12 * 50.0) / 16, 1e-9);
}

TEST(ColorStatisticsTest, AnEmptyMaskGivesZerosAndBadInputsThrow) {
  ColorStatistics statistics;
  statistics.Add(cv::Mat(3, 3, CV_8UC3, cv::Scalar(9, 9, 9)),
                 cv::Mat::zeros(3, 3, CV_8UC1));
  EXPECT_EQ(statistics.pixels(), 0);
  EXPECT_EQ(statistics.MeanRgb(), Eigen::Vector3d::Zero());
  EXPECT_EQ(statistics.MeanPairDifference(), 0.0);
  EXPECT_THROW(statistics.Add(cv::Mat(3, 3, CV_8UC1), cv::Mat(3, 3, CV_8UC1)),
               Error);
  EXPECT_THROW(statistics.Add(cv::Mat(3, 3, CV_8UC3), cv::Mat(3, 4, CV_8UC1)),
               Error);
}

}  // namespace
}  // namespace posesynth

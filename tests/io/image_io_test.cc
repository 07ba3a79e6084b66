#include "posesynth/io/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "io_testing.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

const std::string kRgb =
    POSESYNTH_SOURCE_DIR "/data/lmo/test/000002/rgb/000008.png";

TEST(ImageIoTest, ReadsBundledLmoColourImage) {
  const cv::Mat rgb = ReadColorImage(kRgb);
  EXPECT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.cols, 640);
  EXPECT_EQ(rgb.rows, 480);
  // The same pixels as OpenCV's own colour reader.
  const cv::Mat reference = cv::imread(kRgb, cv::IMREAD_COLOR);
  EXPECT_EQ(cv::norm(rgb, reference, cv::NORM_INF), 0.0);
}

TEST(ImageIoTest, ColourRoundTrip) {
  const io_testing::TempDir dir("image_io_colour");
  cv::Mat bgr(5, 7, CV_8UC3);
  cv::randu(bgr, 0, 256);
  const std::string path = dir.path() + "/new/dirs/colour.png";
  WriteColorImage(path, bgr);
  EXPECT_EQ(cv::norm(ReadColorImage(path), bgr, cv::NORM_INF), 0.0);

  cv::Mat bgra(5, 7, CV_8UC4, cv::Scalar(10, 20, 30, 40));
  cv::imwrite(dir.path() + "/bgra.png", bgra);
  const cv::Mat read = ReadColorImage(dir.path() + "/bgra.png");
  ASSERT_EQ(read.type(), CV_8UC3);
  EXPECT_EQ(read.at<cv::Vec3b>(2, 3), cv::Vec3b(10, 20, 30));
}

TEST(ImageIoTest, DepthRoundTripAppliesDepthScale) {
  const io_testing::TempDir dir("image_io_depth");
  cv::Mat depth_mm(4, 6, CV_32FC1, cv::Scalar(0.0f));
  depth_mm.at<float>(0, 0) = 812.3f;
  depth_mm.at<float>(1, 2) = 6553.5f;  // the largest value at scale 0.1
  depth_mm.at<float>(3, 5) = 0.04f;    // rounds to 0 (no measurement)
  const std::string path = dir.path() + "/d/depth.png";
  WriteDepthImage(path, depth_mm, 0.1);

  const cv::Mat stored = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(stored.type(), CV_16UC1);
  EXPECT_EQ(stored.at<uint16_t>(0, 0), 8123);
  EXPECT_EQ(stored.at<uint16_t>(1, 2), 65535);
  EXPECT_EQ(stored.at<uint16_t>(3, 5), 0);

  const cv::Mat back = ReadDepthImageMm(path, 0.1);
  ASSERT_EQ(back.type(), CV_32FC1);
  EXPECT_NEAR(back.at<float>(0, 0), 812.3f, 1e-3);
  EXPECT_NEAR(back.at<float>(1, 2), 6553.5f, 1e-3);
  EXPECT_EQ(back.at<float>(3, 5), 0.0f);
  EXPECT_EQ(back.at<float>(2, 2), 0.0f);
  // Reading with another scale scales the stored values.
  EXPECT_NEAR(ReadDepthImageMm(path, 1.0).at<float>(0, 0), 8123.0f, 1e-6);
}

TEST(ImageIoTest, DepthWriterRejectsOverflowNegativeAndNan) {
  const io_testing::TempDir dir("image_io_depth_bad");
  const std::string path = dir.path() + "/depth.png";
  cv::Mat depth_mm(2, 2, CV_32FC1, cv::Scalar(100.0f));
  depth_mm.at<float>(1, 0) = 65536.0f;
  io_testing::ExpectErrorContains([&] { WriteDepthImage(path, depth_mm, 1.0); },
                                  {path, "65536", "(0, 1)", "uint16"});
  // 65536 fits at depth_scale 2 (stored 32768).
  WriteDepthImage(path, depth_mm, 2.0);
  EXPECT_FLOAT_EQ(ReadDepthImageMm(path, 2.0).at<float>(1, 0), 65536.0f);

  depth_mm.at<float>(1, 0) = -0.2f;
  io_testing::ExpectErrorContains([&] { WriteDepthImage(path, depth_mm, 1.0); },
                                  {path, "-0.2"});
  depth_mm.at<float>(1, 0) = std::numeric_limits<float>::quiet_NaN();
  io_testing::ExpectErrorContains([&] { WriteDepthImage(path, depth_mm, 1.0); },
                                  {path, "nan"});
  io_testing::ExpectErrorContains(
      [&] { WriteDepthImage(path, cv::Mat(2, 2, CV_16UC1), 1.0); },
      {path, "CV_32FC1"});
  io_testing::ExpectErrorContains(
      [&] { WriteDepthImage(path, cv::Mat(2, 2, CV_32FC1, 1.0f), 0.0); },
      {path, "depth_scale"});
}

TEST(ImageIoTest, MaskRoundTripIsBinary) {
  const io_testing::TempDir dir("image_io_mask");
  cv::Mat mask(3, 4, CV_8UC1, cv::Scalar(0));
  mask.at<uint8_t>(1, 1) = 1;
  mask.at<uint8_t>(2, 3) = 255;
  const std::string path = dir.path() + "/m/mask.png";
  WriteMaskImage(path, mask);
  const cv::Mat back = ReadMaskImage(path);
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(back.at<uint8_t>(1, 1), 255);
  EXPECT_EQ(back.at<uint8_t>(2, 3), 255);
  EXPECT_EQ(back.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(cv::countNonZero(back), 2);
}

TEST(ImageIoTest, ReadersRejectMissingCorruptAndWrongFormats) {
  const io_testing::TempDir dir("image_io_bad");
  const std::string missing = dir.path() + "/missing.png";
  io_testing::ExpectErrorContains([&] { ReadColorImage(missing); },
                                  {missing, "missing"});
  io_testing::ExpectErrorContains([&] { ReadDepthImageMm(missing, 1.0); },
                                  {missing, "missing"});
  io_testing::ExpectErrorContains([&] { ReadMaskImage(missing); },
                                  {missing, "missing"});

  const std::string text = dir.path() + "/text.png";
  io_testing::WriteFile(text, "this is no PNG");
  io_testing::ExpectErrorContains([&] { ReadColorImage(text); },
                                  {text, "unreadable"});

  // A real PNG cut in half.
  std::ifstream source(kRgb, std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(source)),
                        std::istreambuf_iterator<char>());
  const std::string truncated = dir.path() + "/truncated.png";
  io_testing::WriteFile(truncated, png.substr(0, png.size() / 2));
  io_testing::ExpectErrorContains([&] { ReadColorImage(truncated); },
                                  {truncated, "unreadable"});

  // 8-bit images are no BOP depth; colour is no depth and no mask.
  const std::string gray8 = dir.path() + "/gray8.png";
  cv::imwrite(gray8, cv::Mat(3, 3, CV_8UC1, cv::Scalar(7)));
  io_testing::ExpectErrorContains(
      [&] { ReadDepthImageMm(gray8, 1.0); },
      {gray8, "8-bit", "expected 1 channel of 16-bit"});
  io_testing::ExpectErrorContains([&] { ReadColorImage(gray8); },
                                  {gray8, "1 channel(s)"});
  io_testing::ExpectErrorContains([&] { ReadDepthImageMm(kRgb, 1.0); },
                                  {kRgb, "3 channel(s)"});
  io_testing::ExpectErrorContains([&] { ReadMaskImage(kRgb); },
                                  {kRgb, "3 channel(s)"});
  const std::string depth16 = dir.path() + "/depth16.png";
  cv::imwrite(depth16, cv::Mat(3, 3, CV_16UC1, cv::Scalar(700)));
  io_testing::ExpectErrorContains([&] { ReadMaskImage(depth16); },
                                  {depth16, "16-bit"});
  io_testing::ExpectErrorContains([&] { ReadDepthImageMm(depth16, -1.0); },
                                  {depth16, "depth_scale"});
}

TEST(ImageIoTest, WritersRejectWrongTypes) {
  const io_testing::TempDir dir("image_io_write_bad");
  const std::string path = dir.path() + "/x.png";
  io_testing::ExpectErrorContains(
      [&] { WriteColorImage(path, cv::Mat(2, 2, CV_8UC1)); },
      {path, "CV_8UC3"});
  io_testing::ExpectErrorContains(
      [&] { WriteMaskImage(path, cv::Mat(2, 2, CV_8UC3)); }, {path, "CV_8UC1"});
  // A directory where the file should go.
  std::filesystem::create_directories(dir.path() + "/taken.png");
  io_testing::ExpectErrorContains(
      [&] {
        WriteColorImage(dir.path() + "/taken.png", cv::Mat(2, 2, CV_8UC3));
      },
      {"taken.png", "cannot write"});
}

}  // namespace
}  // namespace posesynth

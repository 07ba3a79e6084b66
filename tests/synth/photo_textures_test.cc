#include "posesynth/synth/photo_textures.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

std::string TextureDir(const std::string& name) {
  const std::string dir =
      std::string(POSESYNTH_BINARY_DIR) + "/photo_textures_test/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A 4x2 photo whose texel (row, col) is BGR (10 col, 100 row, 50).
cv::Mat GradientPhoto() {
  cv::Mat photo(2, 4, CV_8UC3);
  for (int row = 0; row < 2; ++row) {
    for (int col = 0; col < 4; ++col) {
      photo.at<cv::Vec3b>(row, col) = cv::Vec3b(10 * col, 100 * row, 50);
    }
  }
  return photo;
}

TEST(PhotoTexturesTest, ReadsTheImagesOfADirectoryInNameOrderAndShrinksThem) {
  const std::string dir = TextureDir("read");
  cv::imwrite(dir + "/b.png", cv::Mat(40, 1000, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite(dir + "/a.jpg", GradientPhoto());
  std::ofstream(dir + "/notes.txt") << "not an image";
  const PhotoTextures textures({dir}, 500);
  ASSERT_EQ(textures.size(), 2);
  EXPECT_EQ(textures.photo(0).size(), cv::Size(4, 2));     // a.jpg
  EXPECT_EQ(textures.photo(1).size(), cv::Size(500, 20));  // b.png, halved
}

TEST(PhotoTexturesTest, NamesAMissingPathAndAFileThatDoesNotDecode) {
  const std::string dir = TextureDir("bad");
  try {
    PhotoTextures({dir + "/missing"});
    FAIL() << "a missing path must throw";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(dir + "/missing"),
              std::string::npos);
  }
  std::ofstream(dir + "/broken.png") << "not a png";
  try {
    PhotoTextures({dir});
    FAIL() << "a corrupt image must throw";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("broken.png"), std::string::npos);
  }
  EXPECT_THROW(PhotoTextures({TextureDir("empty")}), Error);
}

TEST(PhotoTexturesTest, MapsAPlaneMirroredAndShadedByTheGreyLevel) {
  const std::string dir = TextureDir("apply");
  cv::imwrite(dir + "/photo.png", GradientPhoto());
  const PhotoTextures textures({dir});
  // A plane z = 0 seen head-on: pixel (x, y) shows the point (25 x, 25 y, 0)
  // mm; with a texture size of 100 mm one photo spans 4 pixels, the next
  // 4 show it mirrored.
  cv::Mat coordinates(2, 8, CV_32FC3);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 8; ++x) {
      coordinates.at<cv::Vec3f>(y, x) = cv::Vec3f(25.0f * x, 25.0f * y, 0.0f);
    }
  }
  cv::Mat bgr(2, 8, CV_8UC3, cv::Scalar(255, 255, 255));
  bgr.at<cv::Vec3b>(0, 1) = cv::Vec3b(102, 102, 102);  // shade 0.4
  cv::Mat mask(2, 8, CV_8UC1, cv::Scalar(1));
  mask.at<uint8_t>(1, 7) = 0;  // left as it was
  textures.Apply(0, 100.0, 1.0, coordinates, mask, &bgr);
  // u = 25 x / 100: column 4 x u, mirrored for u in [1, 2).
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 50));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(4, 0, 20));  // 0.4 x (10, 0, 50)
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 3), cv::Vec3b(30, 0, 50));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 4), cv::Vec3b(30, 0, 50));  // mirrored
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 6), cv::Vec3b(20, 0, 50));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 7), cv::Vec3b(10, 0, 50));
  // v = 25 y / 100 = 0.25: row 2 x 0.25 = 0; the masked-out pixel keeps
  // its colour.
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 2), cv::Vec3b(20, 0, 50));
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 7), cv::Vec3b(255, 255, 255));
  // An albedo of one half halves the texels.
  cv::Mat dim(2, 8, CV_8UC3, cv::Scalar(255, 255, 255));
  textures.Apply(0, 100.0, 0.5, coordinates, mask, &dim);
  EXPECT_EQ(dim.at<cv::Vec3b>(0, 3), cv::Vec3b(15, 0, 25));
}

TEST(PhotoTexturesTest, TheBackdropIsACropOfAPhotoAtTheImageSize) {
  const std::string dir = TextureDir("backdrop");
  cv::imwrite(dir + "/flat.png", cv::Mat(60, 80, CV_8UC3, cv::Scalar(7, 8, 9)));
  const PhotoTextures textures({dir});
  Rng rng(3);
  const cv::Mat backdrop = textures.RandomBackdrop(32, 24, rng);
  ASSERT_EQ(backdrop.size(), cv::Size(32, 24));
  EXPECT_EQ(backdrop.at<cv::Vec3b>(5, 5), cv::Vec3b(7, 8, 9));
}

}  // namespace
}  // namespace posesynth

#include "posesynth/synth/photo_textures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

bool IsImageFile(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return extension == ".jpg" || extension == ".jpeg" || extension == ".png" ||
         extension == ".webp";
}

// t in texture units -> pixel index in [0, n), the texture mirrored at
// every border so that repeats join without a seam.
int MirroredIndex(double t, int n) {
  const double period = std::fmod(std::fabs(t), 2.0);
  const double u = period < 1.0 ? period : 2.0 - period;
  return std::min(n - 1, static_cast<int>(u * n));
}

}  // namespace

PhotoTextures::PhotoTextures(const std::vector<std::string>& paths,
                             int max_side_px) {
  std::vector<fs::path> files;
  for (const std::string& path : paths) {
    if (fs::is_directory(path)) {
      for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
        if (entry.is_regular_file() && IsImageFile(entry.path())) {
          files.push_back(entry.path());
        }
      }
    } else if (fs::is_regular_file(path)) {
      files.push_back(path);
    } else {
      throw Error(path + ": no such texture file or directory");
    }
  }
  std::sort(files.begin(), files.end());  // the same order on every machine
  for (const fs::path& file : files) {
    cv::Mat photo = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (photo.empty()) {
      throw Error(file.string() + ": not an image OpenCV can decode");
    }
    const double scale =
        static_cast<double>(max_side_px) / std::max(photo.cols, photo.rows);
    if (scale < 1.0) {
      cv::resize(photo, photo, cv::Size(), scale, scale, cv::INTER_AREA);
    }
    photos_.push_back(photo);
  }
  if (photos_.empty()) {
    throw Error("photo textures: no .jpg, .png or .webp image in the paths");
  }
}

cv::Mat PhotoTextures::RandomBackdrop(int width, int height, Rng& rng) const {
  const cv::Mat& photo = photos_[rng.UniformInt(0, size() - 1)];
  // A crop of the photo's aspect ratio, 40-100% of its size.
  const double fraction = rng.Uniform(0.4, 1.0);
  const double aspect = static_cast<double>(width) / height;
  int crop_w = static_cast<int>(fraction * photo.cols);
  int crop_h = static_cast<int>(crop_w / aspect);
  if (crop_h > photo.rows) {
    crop_h = photo.rows;
    crop_w = static_cast<int>(crop_h * aspect);
  }
  crop_w = std::max(1, std::min(crop_w, photo.cols));
  crop_h = std::max(1, std::min(crop_h, photo.rows));
  const int x0 = rng.UniformInt(0, photo.cols - crop_w);
  const int y0 = rng.UniformInt(0, photo.rows - crop_h);
  cv::Mat backdrop;
  cv::resize(photo(cv::Rect(x0, y0, crop_w, crop_h)), backdrop,
             cv::Size(width, height), 0, 0, cv::INTER_LINEAR);
  return backdrop;
}

void PhotoTextures::Apply(int index, double size_mm, double albedo,
                          const cv::Mat& object_coordinates_mm,
                          const cv::Mat& mask, cv::Mat* bgr) const {
  const cv::Mat& photo = photos_.at(index);
  const int rows = bgr->rows, cols = bgr->cols;
  for (int y = 0; y < rows; ++y) {
    const uint8_t* inside = mask.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      if (!inside[x]) continue;
      // The surface normal's dominant axis from the coordinates of the
      // neighbours (forward differences, backward at the last row/column).
      const cv::Vec3f& p = object_coordinates_mm.at<cv::Vec3f>(y, x);
      const cv::Vec3f dx =
          x + 1 < cols ? object_coordinates_mm.at<cv::Vec3f>(y, x + 1) - p
                       : p - object_coordinates_mm.at<cv::Vec3f>(y, x - 1);
      const cv::Vec3f dy =
          y + 1 < rows ? object_coordinates_mm.at<cv::Vec3f>(y + 1, x) - p
                       : p - object_coordinates_mm.at<cv::Vec3f>(y - 1, x);
      const cv::Vec3f normal = dx.cross(dy);
      int axis = 2;
      if (std::fabs(normal[0]) > std::fabs(normal[axis])) axis = 0;
      if (std::fabs(normal[1]) > std::fabs(normal[axis])) axis = 1;
      const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;
      const cv::Vec3b& texel =
          photo.at<cv::Vec3b>(MirroredIndex(p[b] / size_mm, photo.rows),
                              MirroredIndex(p[a] / size_mm, photo.cols));
      cv::Vec3b& out = bgr->at<cv::Vec3b>(y, x);
      const float shade = static_cast<float>(albedo) *
                          (out[0] + out[1] + out[2]) / (3.0f * 255.0f);
      for (int c = 0; c < 3; ++c) {
        out[c] = cv::saturate_cast<uint8_t>(texel[c] * shade);
      }
    }
  }
}

}  // namespace posesynth

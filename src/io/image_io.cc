#include "posesynth/io/image_io.h"

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// cv::imread returns an empty matrix both for a missing file and for one it
// cannot decode; the file's existence tells the two apart.
cv::Mat ReadUnchanged(const std::string& path, const char* what) {
  if (!std::filesystem::is_regular_file(path)) {
    throw Error(path + ": " + what + " image missing");
  }
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(path + ": " + what + " image unreadable (" + e.what() + ")");
  }
  if (image.empty()) {
    throw Error(path + ": " + what +
                " image unreadable (not an image, corrupt or truncated)");
  }
  return image;
}

std::string Describe(const cv::Mat& image) {
  std::ostringstream text;
  const int depth = image.depth();
  text << image.channels() << " channel(s) of "
       << (depth == CV_8U    ? "8-bit"
           : depth == CV_16U ? "16-bit"
           : depth == CV_32F ? "32-bit float"
                             : "type " + std::to_string(depth));
  return text.str();
}

// Encodes by the path's extension and writes the file atomically.
void Write(const std::string& path, const cv::Mat& image, const char* what) {
  const std::string extension = std::filesystem::path(path).extension();
  std::vector<uint8_t> encoded;
  bool ok = false;
  try {
    ok = !extension.empty() && cv::imencode(extension, image, encoded);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write " + what + " image (" + e.what() + ")");
  }
  if (!ok) throw Error(path + ": cannot write " + what + " image");
  WriteFileAtomically(path, std::string(encoded.begin(), encoded.end()));
}

}  // namespace

cv::Mat ReadColorImage(const std::string& path) {
  cv::Mat image = ReadUnchanged(path, "colour");
  if (image.depth() != CV_8U ||
      (image.channels() != 3 && image.channels() != 4)) {
    throw Error(path + ": colour image has " + Describe(image) +
                ", expected 3 (or 4, alpha dropped) 8-bit channels");
  }
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  return image;
}

cv::Mat ReadDepthImageMm(const std::string& path, double depth_scale) {
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    throw Error(path + ": depth_scale " + std::to_string(depth_scale) +
                " is not positive");
  }
  const cv::Mat stored = ReadUnchanged(path, "depth");
  if (stored.type() != CV_16UC1) {
    throw Error(path + ": depth image has " + Describe(stored) +
                ", expected 1 channel of 16-bit");
  }
  cv::Mat depth_mm;
  stored.convertTo(depth_mm, CV_32F, depth_scale);
  return depth_mm;
}

cv::Mat ReadMaskImage(const std::string& path) {
  const cv::Mat stored = ReadUnchanged(path, "mask");
  if (stored.type() != CV_8UC1) {
    throw Error(path + ": mask image has " + Describe(stored) +
                ", expected 1 channel of 8-bit");
  }
  cv::Mat mask;
  cv::compare(stored, 0, mask, cv::CMP_GT);  // any non-zero value is inside
  return mask;
}

void WriteColorImage(const std::string& path, const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw Error(path + ": colour image to write must be a non-empty CV_8UC3");
  }
  Write(path, bgr, "colour");
}

void WriteDepthImage(const std::string& path, const cv::Mat& depth_mm,
                     double depth_scale) {
  if (depth_mm.empty() || depth_mm.type() != CV_32FC1) {
    throw Error(path + ": depth image to write must be a non-empty CV_32FC1");
  }
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    throw Error(path + ": depth_scale " + std::to_string(depth_scale) +
                " is not positive");
  }
  cv::Mat stored(depth_mm.size(), CV_16UC1);
  for (int row = 0; row < depth_mm.rows; ++row) {
    const float* in = depth_mm.ptr<float>(row);
    uint16_t* out = stored.ptr<uint16_t>(row);
    for (int col = 0; col < depth_mm.cols; ++col) {
      const double value = std::round(in[col] / depth_scale);
      if (!std::isfinite(in[col]) || in[col] < 0.0f || value > 65535.0) {
        std::ostringstream message;
        message << path << ": depth " << in[col] << " mm at pixel (" << col
                << ", " << row << ") does not fit uint16 with depth_scale "
                << depth_scale;
        throw Error(message.str());
      }
      out[col] = static_cast<uint16_t>(value);
    }
  }
  Write(path, stored, "depth");
}

void WriteMaskImage(const std::string& path, const cv::Mat& mask) {
  if (mask.empty() || mask.type() != CV_8UC1) {
    throw Error(path + ": mask image to write must be a non-empty CV_8UC1");
  }
  cv::Mat binary;
  cv::compare(mask, 0, binary, cv::CMP_GT);
  Write(path, binary, "mask");
}

}  // namespace posesynth

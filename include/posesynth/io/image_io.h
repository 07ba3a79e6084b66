#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace posesynth {

// PNG reading and writing in the conventions of posesynth:
//   colour: CV_8UC3, BGR (OpenCV's order);
//   depth:  CV_32FC1 in millimetres, 0 where nothing was measured;
//           on disk BOP's uint16 PNG, mm = stored * depth_scale;
//   masks:  CV_8UC1, 255 inside, 0 outside.
// Readers throw posesynth::Error naming the file when it is missing, not a
// PNG, corrupt, or of the wrong channel count or bit depth. Writers create
// missing parent directories and throw when the file cannot be written.

cv::Mat ReadColorImage(const std::string& path);
cv::Mat ReadDepthImageMm(const std::string& path, double depth_scale);
cv::Mat ReadMaskImage(const std::string& path);

void WriteColorImage(const std::string& path, const cv::Mat& bgr);
// Rounds depth_mm / depth_scale to uint16; throws when a value overflows.
void WriteDepthImage(const std::string& path, const cv::Mat& depth_mm,
                     double depth_scale);
void WriteMaskImage(const std::string& path, const cv::Mat& mask);

}  // namespace posesynth

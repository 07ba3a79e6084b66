#include "posesynth/energy/shifted_depth.h"

#include "posesynth/core/error.h"

namespace posesynth {

cv::Mat ShiftedDepth(const cv::Mat& depth_mm, double offset_mm) {
  if (depth_mm.type() != CV_32FC1) {
    throw Error("ShiftedDepth: depth must be CV_32FC1");
  }
  cv::Mat shifted = depth_mm.clone();
  cv::add(shifted, cv::Scalar(offset_mm), shifted, depth_mm > 0.0f);
  return shifted;
}

}  // namespace posesynth

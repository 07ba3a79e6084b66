#pragma once

#include <opencv2/core.hpp>

namespace posesynth {

// The observed depth moved by offset_mm along the viewing rays: every
// measured pixel (d > 0) becomes d + offset_mm, pixels without depth stay 0.
// An energy that takes depth relative to the pose's t_z (CnnEnergy) sees at
// a pose on the depth moved by +k what it sees in its depth channels at the
// pose moved k towards the camera, with its window, the silhouette and the
// forest's prediction left where they were (posesynth_probe_energy's depth
// shifts, the trainer's DepthShiftRanking). Throws posesynth::Error for a
// depth that is not CV_32FC1.
cv::Mat ShiftedDepth(const cv::Mat& depth_mm, double offset_mm);

}  // namespace posesynth

#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "posesynth/eval/evaluation_summary.h"

namespace posesynth {

// The paper's Fig. 5 (Krull et al. 2015, Sec. 4.1) for one evaluation: a bar
// per 10% occlusion bin with the percentage of correct poses (its value above
// it, the number of instances below the axis), the percentage over all
// instances as a red line, axes with ticks and labels. CV_8UC3 BGR, white
// background. Throws posesynth::Error for a size below 400x300.
cv::Mat DrawAccuracyVersusOcclusion(const EvaluationSummary& summary,
                                    int width_px = 900, int height_px = 560);

// Writes that plot as a PNG (parent directories created); throws
// posesynth::Error naming the file when it cannot be written.
void WriteAccuracyVersusOcclusionPlot(const std::string& path,
                                      const EvaluationSummary& summary);

}  // namespace posesynth

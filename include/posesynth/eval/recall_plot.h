#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "posesynth/eval/bop19_score.h"

namespace posesynth {

// BOP 2019's recall against the threshold of correctness, one panel per
// error: VSD (the mean over the tolerances tau at each threshold), MSSD
// (fraction of the diameter), MSPD (px at 640 wide); each panel's average
// recall in its title. CV_8UC3 BGR on white.
cv::Mat DrawRecallCurves(const Bop19Score& score);

// Writes that plot as a PNG; throws posesynth::Error naming the file when it
// cannot be written.
void WriteRecallPlot(const std::string& path, const Bop19Score& score);

}  // namespace posesynth

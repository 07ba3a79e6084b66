#pragma once

#include "posesynth/core/pose.h"

namespace posesynth {

// A pose H with its energy E(H, x): what the hypothesis stage, every
// refinement scheme and the PoseEstimator pass on.
struct ScoredPose {
  Pose pose;
  double energy = 0.0;
};

}  // namespace posesynth

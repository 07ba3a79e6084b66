#pragma once

#include <Eigen/Core>

#include "posesynth/core/rng.h"

namespace posesynth {

// A rotation drawn uniformly (Haar measure) from SO(3): the normalised
// quaternion of four independent standard Gaussians (Shoemake 1992). Its
// angle theta has density (1 - cos theta) / pi on [0, pi].
Eigen::Matrix3d RandomRotation(Rng& rng);

}  // namespace posesynth

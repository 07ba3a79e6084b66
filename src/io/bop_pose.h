#pragma once

// Poses as BOP files store them (cam_R_m2c row-major, cam_t_m2c in mm), read
// with the tolerance real annotations need, shared by the io readers.

#include <array>
#include <string>

#include "posesynth/core/pose.h"

namespace posesynth {

// Pose::FromBop (the rotation nearest to R), with errors that locate the
// value: throws posesynth::Error starting with `where` and naming `key` when
// R or t has non-finite entries, det R <= 0 or |R^T R - I| exceeds
// Pose::kFileRotationTolerance (real annotations are not orthonormal to
// their printed digits: LM-O scene 2 deviates by up to 1.9e-3).
Pose PoseFromBopFile(const std::array<double, 9>& rotation,
                     const std::array<double, 3>& translation_mm,
                     const std::string& key, const std::string& where);

}  // namespace posesynth

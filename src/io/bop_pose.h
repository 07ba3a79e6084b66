#pragma once

// Poses as BOP files store them (cam_R_m2c row-major, cam_t_m2c in mm), read
// with the tolerance real annotations need, shared by the io readers.

#include <array>
#include <string>

#include "posesynth/core/pose.h"

namespace posesynth {

// Largest |R^T R - I| (max entry) accepted in a file. Real annotations are
// not orthonormal to their printed digits: LM-O's scene_gt.json of scene 2
// deviates by up to 1.9e-3 (image 8, instance 3).
constexpr double kBopRotationTolerance = 1e-2;

// The pose with the rotation nearest to R (polar decomposition R = U V^T of
// the SVD R = U S V^T). Throws posesynth::Error starting with `where` and
// naming `key` when R has non-finite entries, det R <= 0 or |R^T R - I|
// exceeds kBopRotationTolerance, or when t is not finite.
Pose PoseFromBopFile(const std::array<double, 9>& rotation,
                     const std::array<double, 3>& translation_mm,
                     const std::string& key, const std::string& where);

}  // namespace posesynth

#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "posesynth/core/pose.h"

namespace posesynth {

// Least-squares rigid transform (Kabsch 1976; Umeyama 1991 without scale):
//   H = argmin_{R in SO(3), t} sum_i |R o_i + t - c_i|^2,
// solved from the SVD of the cross-covariance  S = sum (c_i - c)(o_i - o)^T
// = U D V^T  as  R = U diag(1, 1, det(U V^T)) V^T,  t = c - R o.
// The diag(...) term keeps R a rotation when the best orthogonal fit would
// be a reflection.
//
// Returns nullopt for degenerate input: fewer than 3 pairs, sizes that
// differ, non-finite points, or object points that are coincident or
// collinear (second singular value of the centred object points below
// kDegenerateSpreadMm), for which the rotation is not determined.
constexpr double kDegenerateSpreadMm = 1e-6;

std::optional<Pose> Kabsch(
    const std::vector<Eigen::Vector3d>& object_points_mm,
    const std::vector<Eigen::Vector3d>& camera_points_mm);

}  // namespace posesynth

#pragma once

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

#include <array>

#include "posesynth/core/pose.h"

namespace posesynth {

// A pose as one Ceres parameter block of 7 doubles: the rotation as an Eigen
// quaternion (x, y, z, w) followed by the translation in mm. Its manifold is
// SO(3) x R^3: Plus(x, delta) = (exp(delta_0:3) * q, t + delta_3:6), tangent
// size 6. (This is the product manifold, not SE(3)'s group exponential; both
// are retractions, and this one keeps rotation and translation steps
// independent, which suits numeric differentiation.)
using So3R3Manifold = ceres::ProductManifold<ceres::EigenQuaternionManifold,
                                             ceres::EuclideanManifold<3>>;

constexpr int kPoseParameterSize = 7;
constexpr int kPoseTangentSize = 6;

using PoseParameters = std::array<double, kPoseParameterSize>;

PoseParameters PoseToParameters(const Pose& pose);
// Normalises the quaternion; throws posesynth::Error on a zero or NaN one.
Pose PoseFromParameters(const double* parameters);

}  // namespace posesynth

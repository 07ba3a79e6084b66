#pragma once

#include <Eigen/Core>

#include "posesynth/core/pose.h"

namespace posesynth {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// The exponential and logarithm maps of SO(3) and SE(3).
//
// SO(3): for omega = theta * a (|a| = 1, theta in radians),
//   exp(omega) = I + sin(theta) [a]x + (1 - cos(theta)) [a]x^2   (Rodrigues).
// SE(3): for xi = (omega, v) with v in mm,
//   exp(xi) = (exp(omega), V(omega) v),
//   V = I + (1 - cos theta)/theta^2 [omega]x + (theta - sin theta)/theta^3
//   [omega]x^2.
// Taylor expansions are used for theta < 1e-4; near theta = pi, log(R) takes
// the axis from the largest column of (R + I) / 2 = a a^T instead of from
// the vanishing skew part.
Eigen::Matrix3d SkewSymmetric(const Eigen::Vector3d& v);
Eigen::Matrix3d SO3Exp(const Eigen::Vector3d& omega_rad);
Eigen::Vector3d SO3Log(const Eigen::Matrix3d& rotation);  // |result| <= pi
Pose SE3Exp(const Vector6d& xi);  // xi = (omega_rad, v_mm)
Vector6d SE3Log(const Pose& pose);

// The pose a fraction t of the way from `from` to `to`:
//   R(t) = R_from exp(t log(R_from^T R_to)),  T(t) = (1 - t) T_from + t T_to,
// the rotation's geodesic about the object's origin and a straight line in
// translation (t = 0: from, t = 1: to).
Pose InterpolatePose(const Pose& from, const Pose& to, double t);

}  // namespace posesynth

#pragma once

#include <Eigen/Core>
#include <vector>

#include "posesynth/core/pose.h"

namespace posesynth {

// The minimal solver of the hypothesis stage as a RANSAC estimator concept
// (in the manner of COLMAP's estimators): from n >= 3 pairs of object points
// X (mm, object frame) and camera points Y (mm), the rigid transform
// H = argmin sum_i |R X_i + t - Y_i|^2 by Kabsch's method (core/kabsch.h).
// Residual of a pair: |H X_i - Y_i| in mm.
class RigidTransformEstimator {
 public:
  using X_t = Eigen::Vector3d;  // object point, mm
  using Y_t = Eigen::Vector3d;  // camera point, mm
  using M_t = Pose;             // object to camera

  static constexpr int kMinNumSamples = 3;

  // No model (empty) for degenerate points (collinear, coincident).
  static std::vector<M_t> Estimate(const std::vector<X_t>& object_points_mm,
                                   const std::vector<Y_t>& camera_points_mm);

  static void Residuals(const std::vector<X_t>& object_points_mm,
                        const std::vector<Y_t>& camera_points_mm,
                        const M_t& pose, std::vector<double>* residuals_mm);
};

}  // namespace posesynth

#pragma once

#include <Eigen/Dense>
#include <array>

namespace posesynth {

// A rigid transform H = (R, t) from the object frame to the camera frame
// (Krull et al. 2015, Sec. 3.1): x_camera = R x_object + t, t in millimetres.
class Pose {
 public:
  Pose();  // identity
  // Throws posesynth::Error if R is not a rotation (|R^T R - I| > 1e-4,
  // det R < 0) or anything is not finite.
  Pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_mm);

  // BOP's cam_R_m2c (row-major 3x3) and cam_t_m2c (mm). Accepts |R^T R - I|
  // up to 1e-2 (real annotations deviate by up to 2e-3) and re-orthonormalises
  // R; throws on NaN or on a matrix that is no rotation.
  // The largest |R^T R - I| (max entry) FromBop accepts.
  static constexpr double kFileRotationTolerance = 1e-2;
  static Pose FromBop(const std::array<double, 9>& cam_R_m2c,
                      const std::array<double, 3>& cam_t_m2c_mm);
  std::array<double, 9> BopRotation() const;  // row-major
  std::array<double, 3> BopTranslationMm() const;

  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation_mm() const { return translation_mm_; }

  // (this * other)(x) = this(other(x)).
  Pose operator*(const Pose& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& point_mm) const {
    return rotation_ * point_mm + translation_mm_;
  }
  Pose Inverse() const;

 private:
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d translation_mm_;
};

// Angle of R_a R_b^T in radians, in [0, pi].
double RotationAngleBetween(const Eigen::Matrix3d& rotation_a,
                            const Eigen::Matrix3d& rotation_b);

}  // namespace posesynth

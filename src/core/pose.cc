#include "posesynth/core/pose.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// A Pose's rotation must be orthonormal to 1e-4. Files are read with
// Pose::kFileRotationTolerance (1e-2):
// BOP stores 8 digits, and LM-O's ground truth deviates by up to 2e-3
// (scene 2, image 8, object 8); FromBop re-orthonormalises what it reads.
constexpr double kOrthonormalityTolerance = 1e-4;

void CheckRotation(const Eigen::Matrix3d& rotation, const char* what,
                   double tolerance = kOrthonormalityTolerance) {
  if (!rotation.allFinite()) {
    throw Error(std::string(what) + ": rotation has non-finite entries");
  }
  const double error =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity())
          .cwiseAbs()
          .maxCoeff();
  if (error > tolerance || rotation.determinant() < 0.0) {
    std::ostringstream message;
    message << what << ": matrix is not a rotation (|R^T R - I| = " << error
            << ", det = " << rotation.determinant() << ")";
    throw Error(message.str());
  }
}

// The rotation nearest to an almost-orthonormal matrix (polar decomposition).
Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& matrix) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      matrix, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

}  // namespace

Pose::Pose()
    : rotation_(Eigen::Matrix3d::Identity()),
      translation_mm_(Eigen::Vector3d::Zero()) {}

Pose::Pose(const Eigen::Matrix3d& rotation,
           const Eigen::Vector3d& translation_mm)
    : rotation_(rotation), translation_mm_(translation_mm) {
  CheckRotation(rotation_, "Pose");
  if (!translation_mm_.allFinite()) {
    throw Error("Pose: translation has non-finite entries");
  }
}

Pose Pose::FromBop(const std::array<double, 9>& cam_R_m2c,
                   const std::array<double, 3>& cam_t_m2c_mm) {
  Eigen::Matrix3d rotation;
  rotation << cam_R_m2c[0], cam_R_m2c[1], cam_R_m2c[2], cam_R_m2c[3],
      cam_R_m2c[4], cam_R_m2c[5], cam_R_m2c[6], cam_R_m2c[7], cam_R_m2c[8];
  CheckRotation(rotation, "cam_R_m2c", Pose::kFileRotationTolerance);
  return Pose(
      Orthonormalize(rotation),
      Eigen::Vector3d(cam_t_m2c_mm[0], cam_t_m2c_mm[1], cam_t_m2c_mm[2]));
}

std::array<double, 9> Pose::BopRotation() const {
  std::array<double, 9> values;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col)
      values[3 * row + col] = rotation_(row, col);
  }
  return values;
}

std::array<double, 3> Pose::BopTranslationMm() const {
  return {translation_mm_.x(), translation_mm_.y(), translation_mm_.z()};
}

Pose Pose::operator*(const Pose& other) const {
  Pose result;
  result.rotation_ = rotation_ * other.rotation_;
  result.translation_mm_ = rotation_ * other.translation_mm_ + translation_mm_;
  return result;
}

Pose Pose::Inverse() const {
  Pose result;
  result.rotation_ = rotation_.transpose();
  result.translation_mm_ = -(rotation_.transpose() * translation_mm_);
  return result;
}

double RotationAngleBetween(const Eigen::Matrix3d& rotation_a,
                            const Eigen::Matrix3d& rotation_b) {
  const double cosine =
      ((rotation_a * rotation_b.transpose()).trace() - 1.0) / 2.0;
  return std::acos(std::clamp(cosine, -1.0, 1.0));
}

}  // namespace posesynth

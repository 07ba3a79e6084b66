#include "posesynth/core/kabsch.h"

#include <Eigen/SVD>

namespace posesynth {

std::optional<Pose> Kabsch(
    const std::vector<Eigen::Vector3d>& object_points_mm,
    const std::vector<Eigen::Vector3d>& camera_points_mm) {
  const size_t n = object_points_mm.size();
  if (n < 3 || camera_points_mm.size() != n) return std::nullopt;
  Eigen::Vector3d object_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d camera_mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    if (!object_points_mm[i].allFinite() || !camera_points_mm[i].allFinite()) {
      return std::nullopt;
    }
    object_mean += object_points_mm[i];
    camera_mean += camera_points_mm[i];
  }
  object_mean /= static_cast<double>(n);
  camera_mean /= static_cast<double>(n);

  Eigen::Matrix3d cross_covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d object_scatter = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d o = object_points_mm[i] - object_mean;
    cross_covariance += (camera_points_mm[i] - camera_mean) * o.transpose();
    object_scatter += o * o.transpose();
  }
  // Collinear or coincident object points: the scatter has rank < 2.
  const Eigen::JacobiSVD<Eigen::Matrix3d> scatter_svd(object_scatter);
  if (std::sqrt(scatter_svd.singularValues()[1]) < kDegenerateSpreadMm) {
    return std::nullopt;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(
      cross_covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();
  correction(2, 2) =
      (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0
                                                                      : 1.0;
  const Eigen::Matrix3d rotation =
      svd.matrixU() * correction * svd.matrixV().transpose();
  return Pose(rotation, camera_mean - rotation * object_mean);
}

}  // namespace posesynth

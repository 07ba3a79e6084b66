#include "posesynth/estimate/rigid_transform_estimator.h"

#include <optional>

#include "posesynth/core/kabsch.h"

namespace posesynth {

std::vector<RigidTransformEstimator::M_t> RigidTransformEstimator::Estimate(
    const std::vector<X_t>& object_points_mm,
    const std::vector<Y_t>& camera_points_mm) {
  const std::optional<Pose> pose = Kabsch(object_points_mm, camera_points_mm);
  if (!pose) return {};
  return {*pose};
}

void RigidTransformEstimator::Residuals(
    const std::vector<X_t>& object_points_mm,
    const std::vector<Y_t>& camera_points_mm, const M_t& pose,
    std::vector<double>* residuals_mm) {
  residuals_mm->resize(object_points_mm.size());
  for (size_t i = 0; i < object_points_mm.size(); ++i) {
    (*residuals_mm)[i] =
        (pose * object_points_mm[i] - camera_points_mm[i]).norm();
  }
}

}  // namespace posesynth

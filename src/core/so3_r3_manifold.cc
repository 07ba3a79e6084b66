#include "posesynth/core/so3_r3_manifold.h"

#include <Eigen/Geometry>
#include <cmath>

#include "posesynth/core/error.h"

namespace posesynth {

PoseParameters PoseToParameters(const Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  const Eigen::Vector3d& t = pose.translation_mm();
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

Pose PoseFromParameters(const double* parameters) {
  Eigen::Quaterniond q(parameters[3], parameters[0], parameters[1],
                       parameters[2]);
  const double norm = q.norm();
  if (!std::isfinite(norm) || norm < 1e-12) {
    throw Error("pose parameters: quaternion is zero or not finite");
  }
  q.coeffs() /= norm;
  return Pose(q.toRotationMatrix(),
              Eigen::Vector3d(parameters[4], parameters[5], parameters[6]));
}

}  // namespace posesynth

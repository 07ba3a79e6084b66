#include "posesynth/core/random_rotation.h"

#include <Eigen/Geometry>

namespace posesynth {

Eigen::Matrix3d RandomRotation(Rng& rng) {
  Eigen::Vector4d q;
  do {
    for (int i = 0; i < 4; ++i) q[i] = rng.Gaussian();
  } while (q.norm() < 1e-9);
  q.normalize();
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
}

}  // namespace posesynth

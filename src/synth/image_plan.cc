#include "image_plan.h"

#include <Eigen/Geometry>
#include <cmath>

namespace posesynth {
namespace generation {

int Pick(const std::vector<int>& items, Rng& rng) {
  return items[rng.UniformInt(0, static_cast<int>(items.size()) - 1)];
}

Eigen::Matrix3d RotationWithNormal(const Eigen::Vector3d& normal, Rng& rng) {
  const Eigen::Matrix3d align =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal)
          .toRotationMatrix();
  return align *
         Eigen::AngleAxisd(rng.Uniform(0, 2 * M_PI), Eigen::Vector3d::UnitZ())
             .toRotationMatrix();
}

}  // namespace generation
}  // namespace posesynth

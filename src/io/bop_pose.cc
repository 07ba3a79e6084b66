#include "bop_pose.h"

#include <cmath>
#include <sstream>

#include "posesynth/core/error.h"

namespace posesynth {

Pose PoseFromBopFile(const std::array<double, 9>& rotation,
                     const std::array<double, 3>& translation_mm,
                     const std::string& key, const std::string& where) {
  const Eigen::Matrix3d r =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
          rotation.data());
  const Eigen::Vector3d t(translation_mm[0], translation_mm[1],
                          translation_mm[2]);
  if (!r.allFinite() || !t.allFinite()) {
    throw Error(where + ": '" + key + "' has non-finite values");
  }
  const double error =
      (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = r.determinant();
  if (error > Pose::kFileRotationTolerance || det <= 0.0) {
    std::ostringstream message;
    message << where << ": '" << key
            << "' is not a rotation (|R^T R - I| = " << error
            << ", det = " << det << ")";
    throw Error(message.str());
  }
  return Pose::FromBop(rotation, translation_mm);
}

}  // namespace posesynth

#include "posesynth/eval/symmetry_transformations.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

std::vector<Pose> SymmetryTransformations(const ModelInfo& info,
                                          double max_sym_disc_step) {
  if (!(max_sym_disc_step > 0.0)) {
    throw Error(
        "SymmetryTransformations: max_sym_disc_step must be positive, "
        "got " +
        std::to_string(max_sym_disc_step));
  }
  std::vector<Pose> discrete = {Pose()};
  discrete.insert(discrete.end(), info.symmetries_discrete.begin(),
                  info.symmetries_discrete.end());

  std::vector<Pose> continuous;
  for (const ContinuousSymmetry& symmetry : info.symmetries_continuous) {
    const double axis_norm = symmetry.axis.norm();
    if (!(axis_norm > 0.0) || !std::isfinite(axis_norm)) {
      throw Error(
          "SymmetryTransformations: continuous symmetry with a zero or "
          "non-finite axis");
    }
    const Eigen::Vector3d axis = symmetry.axis / axis_norm;
    const int num_steps = static_cast<int>(std::ceil(M_PI / max_sym_disc_step));
    const double step_rad = 2.0 * M_PI / num_steps;
    for (int k = 0; k < num_steps; ++k) {
      const Eigen::Matrix3d rotation =
          Eigen::AngleAxisd(k * step_rad, axis).toRotationMatrix();
      continuous.emplace_back(
          rotation, symmetry.offset_mm - rotation * symmetry.offset_mm);
    }
  }
  if (continuous.empty()) return discrete;

  std::vector<Pose> combined;
  combined.reserve(discrete.size() * continuous.size());
  for (const Pose& d : discrete) {
    for (const Pose& c : continuous) combined.push_back(c * d);
  }
  return combined;
}

}  // namespace posesynth

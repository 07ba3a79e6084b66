#pragma once

#include <memory>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {

// Pose errors exactly as the BOP toolkit defines them (Hodan et al. 2018,
// 2020), for one object model (preferably the models_eval/ mesh):
//   ADD   mean_x |H_e x - H_g x|                          (Hinterstoisser 2012)
//   ADD-S mean_x min_y |H_e x - H_g y|                     (nearest neighbour)
//   MSSD  min_S max_x |H_e x - H_g S x|                    (over symmetries S)
//   MSPD  min_S max_x |pi(H_e x) - pi(H_g S x)|  in px
// Symmetries come from models_info (continuous ones discretised as the
// toolkit does).
class PoseErrors {
 public:
  explicit PoseErrors(const ObjectModel& model);
  ~PoseErrors();
  PoseErrors(PoseErrors&&) noexcept;

  double AddMm(const Pose& estimate, const Pose& truth) const;
  double AddsMm(const Pose& estimate, const Pose& truth) const;
  double MssdMm(const Pose& estimate, const Pose& truth) const;
  double MspdPx(const Pose& estimate, const Pose& truth,
                const Camera& camera) const;
  static double RotationErrorDeg(const Pose& estimate, const Pose& truth);
  static double TranslationErrorMm(const Pose& estimate, const Pose& truth);

  // The paper's criterion (Krull et al. 2015, Sec. 4.1): ADD (ADD-S for a
  // model with symmetries) below 10% of the diameter.
  bool IsCorrect(const Pose& estimate, const Pose& truth) const;
  double diameter_mm() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace posesynth

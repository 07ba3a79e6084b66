#pragma once

#include <memory>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/eval/symmetry_transformations.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {

// The threshold of the paper's criterion, as a fraction of the object diameter
// (Krull et al. 2015, Sec. 4.1, after Hinterstoisser et al. 2012).
constexpr double kPaperCorrectFractionOfDiameter = 0.1;

// Pose errors exactly as the BOP toolkit defines them (Hodan et al. 2018,
// 2020), for one object model (preferably the models_eval/ mesh):
//   ADD   mean_x |H_e x - H_g x|                          (Hinterstoisser 2012)
//   ADD-S mean_x min_y |H_g x - H_e y|                     (nearest neighbour)
//   MSSD  min_S max_x |H_e x - H_g S x|                    (over symmetries S)
//   MSPD  min_S max_x |pi(H_e x) - pi(H_g S x)|  in px
// Symmetries come from models_info (continuous ones discretised as the
// toolkit does, see SymmetryTransformations). ADD-S uses a k-d tree over the
// vertices in the object frame, built once: since rigid motions keep
// distances, min_y |H_g x - H_e y| = min_y |H_e^-1 H_g x - y|; this is the
// toolkit's adi (for every vertex in the ground-truth pose, the nearest
// vertex in the estimated pose).
// Throws posesynth::Error on a model without vertices or without a positive
// diameter.
class PoseErrors {
 public:
  explicit PoseErrors(const ObjectModel& model);
  ~PoseErrors();
  PoseErrors(PoseErrors&&) noexcept;
  PoseErrors& operator=(PoseErrors&&) noexcept;

  // Errors in mm of the pose estimate H_e w.r.t. the ground truth H_g.
  double AddMm(const Pose& estimate, const Pose& truth) const;
  double AddsMm(const Pose& estimate, const Pose& truth) const;
  double MssdMm(const Pose& estimate, const Pose& truth) const;
  double MspdPx(const Pose& estimate, const Pose& truth,
                const Camera& camera) const;
  // BOP's re: angle of R_e R_g^-1 in degrees; te: |t_e - t_g| in mm.
  static double RotationErrorDeg(const Pose& estimate, const Pose& truth);
  static double TranslationErrorMm(const Pose& estimate, const Pose& truth);

  // The paper's criterion (Krull et al. 2015, Sec. 4.1): ADD (ADD-S for a
  // model with symmetries) below 10% of the diameter.
  bool IsCorrect(const Pose& estimate, const Pose& truth) const;
  // The same with another fraction of the diameter as threshold.
  bool IsCorrect(const Pose& estimate, const Pose& truth,
                 double fraction_of_diameter) const;
  // The error the criterion thresholds: ADD-S when the model has symmetries,
  // ADD otherwise.
  double CriterionErrorMm(const Pose& estimate, const Pose& truth) const;
  bool uses_adds() const;  // the model has symmetries in models_info
  double diameter_mm() const;
  int num_vertices() const;
  const std::vector<Pose>& symmetries() const;  // identity first

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace posesynth

#pragma once

#include "posesynth/core/pose.h"
#include "posesynth/energy/energy.h"
#include "posesynth/eval/pose_errors.h"

namespace posesynth {

// A diagnostic, never a method: the error of H against the known truth as
// an energy,
//   E(H) = e(H, H_gt) / diameter,
// with e the criterion error of PoseErrors (ADD, or ADD-S for an object
// with symmetries), so that E < 0.1 exactly where Krull et al. 2015,
// Sec. 4.1, count H correct. Choosing by it among a search's candidates
// gives the share of instances for which the search found a correct pose
// at all: the ceiling of every energy that judges the same candidates.
class OracleEnergy : public Energy {
 public:
  // The instance judged next: its object's errors (kept alive by the
  // caller) and its truth.
  void SetTruth(const PoseErrors* errors, const Pose& truth);

  // Throws posesynth::Error before SetTruth.
  double Evaluate(const Observation& observation, const Pose& pose) override;

 private:
  const PoseErrors* errors_ = nullptr;
  Pose truth_;
};

}  // namespace posesynth

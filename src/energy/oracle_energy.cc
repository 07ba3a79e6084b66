#include "posesynth/energy/oracle_energy.h"

#include "posesynth/core/error.h"

namespace posesynth {

void OracleEnergy::SetTruth(const PoseErrors* errors, const Pose& truth) {
  errors_ = errors;
  truth_ = truth;
}

double OracleEnergy::Evaluate(const Observation& /*observation*/,
                              const Pose& pose) {
  if (!errors_) throw Error("OracleEnergy: no truth set");
  ++cost_.evaluations;
  return errors_->CriterionErrorMm(pose, truth_) / errors_->diameter_mm();
}

}  // namespace posesynth

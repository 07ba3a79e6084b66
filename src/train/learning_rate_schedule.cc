#include "posesynth/train/learning_rate_schedule.h"

#include "posesynth/core/error.h"

namespace posesynth {

void LearningRateSchedule::Validate() const {
  if (!(gamma0 > 0.0) || !(lambda >= 0.0) || !(scale > 0.0) ||
      steps_per_cycle <= 0) {
    throw Error(
        "LearningRateSchedule: need gamma0 > 0, lambda >= 0, scale > 0 and "
        "steps_per_cycle > 0");
  }
}

double LearningRateSchedule::Gamma(int cycle) const {
  return gamma0 / (1.0 + gamma0 * lambda * cycle);
}

double LearningRateSchedule::Rate(int step) const {
  return scale * Gamma(step / steps_per_cycle);
}

}  // namespace posesynth

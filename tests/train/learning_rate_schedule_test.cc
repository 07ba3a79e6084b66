#include "posesynth/train/learning_rate_schedule.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TEST(LearningRateScheduleTest, PaperScheduleDecaysPerValidationCycle) {
  LearningRateSchedule schedule;  // gamma0 = 10, lambda = 0.5 (Sec. 4.2)
  schedule.scale = 1.0;
  // gamma_t = 10 / (1 + 5 t): 10, 10/6, 10/11, ...
  EXPECT_DOUBLE_EQ(schedule.Gamma(0), 10.0);
  EXPECT_DOUBLE_EQ(schedule.Gamma(1), 10.0 / 6.0);
  EXPECT_DOUBLE_EQ(schedule.Gamma(2), 10.0 / 11.0);
  // Constant within a cycle of 5 steps, adjusted after it.
  EXPECT_DOUBLE_EQ(schedule.Rate(0), 10.0);
  EXPECT_DOUBLE_EQ(schedule.Rate(4), 10.0);
  EXPECT_DOUBLE_EQ(schedule.Rate(5), 10.0 / 6.0);
  EXPECT_DOUBLE_EQ(schedule.Rate(14), 10.0 / 11.0);
  schedule.scale = 1e-3;
  EXPECT_DOUBLE_EQ(schedule.Rate(5), 1e-3 * 10.0 / 6.0);
}

TEST(LearningRateScheduleTest, RefusesBadSettings) {
  LearningRateSchedule schedule;
  EXPECT_NO_THROW(schedule.Validate());
  schedule.scale = 0.0;
  EXPECT_THROW(schedule.Validate(), Error);
  schedule = LearningRateSchedule();
  schedule.steps_per_cycle = 0;
  EXPECT_THROW(schedule.Validate(), Error);
}

}  // namespace
}  // namespace posesynth

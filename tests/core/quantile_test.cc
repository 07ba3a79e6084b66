#include "posesynth/core/quantile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TEST(QuantileTest, InterpolatesBetweenOrderStatistics) {
  // Unsorted on purpose: 1 2 3 4 10.
  const std::vector<double> values = {10.0, 2.0, 4.0, 1.0, 3.0};
  EXPECT_DOUBLE_EQ(Quantile(values, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(values, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(Quantile(values, 1.0), 10.0);
  // p = 0.9 * 4 = 3.6: 4 + 0.6 (10 - 4).
  EXPECT_DOUBLE_EQ(Quantile(values, 0.9), 7.6);
  EXPECT_DOUBLE_EQ(Quantile(values, 0.25), 2.0);
}

TEST(QuantileTest, EvenCountMedianIsTheMeanOfTheMiddleTwo) {
  EXPECT_DOUBLE_EQ(Quantile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({7.0}, 0.3), 7.0);
  EXPECT_DOUBLE_EQ(Quantile({5.0, 5.0, 5.0}, 0.7), 5.0);
}

TEST(QuantileTest, EmptyIsZeroAndQOutsideTheUnitIntervalIsRefused) {
  EXPECT_DOUBLE_EQ(Quantile({}, 0.5), 0.0);
  EXPECT_THROW(Quantile({1.0}, -0.1), Error);
  EXPECT_THROW(Quantile({1.0}, 1.5), Error);
  EXPECT_THROW(Quantile({1.0}, std::nan("")), Error);
}

}  // namespace
}  // namespace posesynth

#include "posesynth/core/rng.h"

#include <gtest/gtest.h>

namespace posesynth {
namespace {

TEST(RngTest, SameSeedSameSequenceDifferentSeedDifferent) {
  Rng a(5), b(5), c(6);
  bool any_difference = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Uniform();
    EXPECT_EQ(x, b.Uniform());
    any_difference |= (x != c.Uniform());
  }
  EXPECT_TRUE(any_difference);
}

TEST(RngTest, ForkedStreamsDependOnlyOnSeedAndStream) {
  Rng a(5);
  a.Uniform();  // consuming the parent does not change its forks
  Rng b(5);
  EXPECT_EQ(a.Fork(3).Uniform(), b.Fork(3).Uniform());
  EXPECT_NE(b.Fork(3).Uniform(), b.Fork(4).Uniform());
}

}  // namespace
}  // namespace posesynth

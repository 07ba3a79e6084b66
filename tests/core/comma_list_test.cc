// SplitCommas: every item of a comma-separated list in order, the empty ones
// included, so that a caller can refuse or skip them.
#include "posesynth/core/comma_list.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace posesynth {
namespace {

using Items = std::vector<std::string>;

TEST(SplitCommasTest, GivesEveryItemInOrder) {
  EXPECT_EQ(SplitCommas("a.pscnn,b.pscnn,c"),
            (Items{"a.pscnn", "b.pscnn", "c"}));
  EXPECT_EQ(SplitCommas("one"), (Items{"one"}));
}

TEST(SplitCommasTest, KeepsEmptyItems) {
  EXPECT_EQ(SplitCommas(""), (Items{""}));
  EXPECT_EQ(SplitCommas("a,,b"), (Items{"a", "", "b"}));
  EXPECT_EQ(SplitCommas(",a"), (Items{"", "a"}));
  EXPECT_EQ(SplitCommas("a,"), (Items{"a", ""}));
  EXPECT_EQ(SplitCommas(","), (Items{"", ""}));
}

}  // namespace
}  // namespace posesynth

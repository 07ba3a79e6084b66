#include "posesynth/cnn/cnn_architecture.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TEST(CnnArchitectureTest, PaperNetworkHas729217Parameters) {
  const CnnArchitecture paper;  // Krull et al. 2015, Sec. 3.3
  // C1 (9*6+1)*128, C2 and C3 (9*128+1)*128, C4 (9*128+1)*256,
  // F1 and F2 (256+1)*256, F3 (256+1)*1.
  const int64_t expected = (9 * 6 + 1) * 128 + 2 * (9 * 128 + 1) * 128 +
                           (9 * 128 + 1) * 256 + 2 * (256 + 1) * 256 + 257;
  EXPECT_EQ(expected, 729217);
  EXPECT_EQ(paper.NumParameters(), expected);
}

TEST(CnnArchitectureTest, ForwardFlopOfPaperNetworkIsAbout4Point6G) {
  // 98^2*54*128 + 96^2*1152*128 + 46^2*1152*128 + 44^2*1152*256 multiply-adds
  // (plus 131k for the dense layers), times two.
  EXPECT_NEAR(CnnArchitecture().ForwardFlop() / 1e9, 4.6, 0.1);
}

TEST(CnnArchitectureTest, RefusesInputsTooSmallAndZeroWidths) {
  CnnArchitecture a;
  a.input_size_px = 13;
  EXPECT_THROW(a.Validate(), Error);
  a.input_size_px = 14;
  EXPECT_NO_THROW(a.Validate());
  a.conv3 = 0;
  EXPECT_THROW(a.Validate(), Error);
}

// Widths beyond kMaxWidth are refused, so that NumParameters of any accepted
// architecture is exact (a weights file of width 2^31 overflowed it).
TEST(CnnArchitectureTest, RefusesWidthsBeyondTheMaximum) {
  CnnArchitecture a;
  a.conv1 = a.conv2 = a.conv3 = a.conv4 = CnnArchitecture::kMaxWidth;
  a.fc1 = a.fc2 = a.input_channels = CnnArchitecture::kMaxWidth;
  EXPECT_NO_THROW(a.Validate());
  const int64_t w = CnnArchitecture::kMaxWidth;
  EXPECT_EQ(a.NumParameters(),
            4 * (9 * w + 1) * w + 2 * (w + 1) * w + (w + 1) * 1);
  a.fc2 = CnnArchitecture::kMaxWidth + 1;
  EXPECT_THROW(a.Validate(), Error);
  a.fc2 = 2147483647;
  EXPECT_THROW(a.Validate(), Error);
}

// The global pool is the paper's max unless asked, is part of the
// architecture's identity and of its description, and parses from its name.
TEST(CnnArchitectureTest, GlobalPoolIsMaxByDefaultAndParsesByName) {
  CnnArchitecture max_pool;
  EXPECT_EQ(max_pool.global_pool, GlobalPool::kMax);
  CnnArchitecture mean_pool;
  mean_pool.global_pool = ParseGlobalPool("mean");
  EXPECT_EQ(mean_pool.global_pool, GlobalPool::kMean);
  EXPECT_EQ(ParseGlobalPool("max"), GlobalPool::kMax);
  EXPECT_NE(max_pool, mean_pool);
  EXPECT_EQ(mean_pool.NumParameters(), max_pool.NumParameters());
  EXPECT_NE(max_pool.ToString().find("-256-maxpool,"), std::string::npos)
      << max_pool.ToString();
  EXPECT_NE(mean_pool.ToString().find("-256-meanpool,"), std::string::npos)
      << mean_pool.ToString();
  try {
    ParseGlobalPool("average");
    ADD_FAILURE() << "'average' parsed";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()),
              "global pool 'average' is neither 'max' (the paper's) nor "
              "'mean'");
  }
}

}  // namespace
}  // namespace posesynth

#include "posesynth/energy/channel_swap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "one_channel_network_testing.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"
#include "synthetic_frame_testing.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::NetworkReadingOnly;
using testing::SmallCnnArchitecture;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

class ChannelSwapTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ConfigureAllocatorForTorch(2); }
  // The generated frame with a band of missing depth across the object
  // (its centre projects near column 173), so that the depth mask varies.
  ChannelSwapTest() : frame_(MakeSyntheticFrame(SyntheticFrameOptions())) {
    frame_.depth_mm.colRange(160, 176).setTo(0.0f);
  }

  // The truth turned by 8 degrees and moved 6 mm sideways, and turned by 4
  // degrees about another axis and moved 40 mm away from the camera (a turn
  // alone leaves the observed channels, whose window follows the pose's
  // projection and scale, and a move alone hardly changes the rendered
  // ones).
  std::vector<Pose> Moved() const {
    const Eigen::Vector3d t = frame_.truth.translation_mm();
    const Eigen::Matrix3d r = frame_.truth.rotation();
    return {Pose(SO3Exp(Eigen::Vector3d(0.14, 0, 0)) * r,
                 t + Eigen::Vector3d(6, 0, 0)),
            Pose(SO3Exp(Eigen::Vector3d(0, 0.05, 0.05)) * r,
                 t + Eigen::Vector3d(0, 0, 40))};
  }

  SyntheticFrame frame_;
};

TEST_F(ChannelSwapTest, OnlyTheChannelTheNetworkReadsCarriesItsChange) {
  const std::vector<Pose> moved = Moved();
  for (int c = 0; c < CnnEnergy::kNumChannels; ++c) {
    CnnEnergy energy(NetworkReadingOnly(c), CnnEnergyConfig());
    const double f_reference =
        energy.Evaluate(frame_.observation(), frame_.truth);
    const std::vector<double> f_moved =
        energy.EvaluateBatch(frame_.observation(), moved);
    const std::vector<double> swapped =
        ChannelSwapEnergies(energy, frame_.observation(), frame_.truth, moved);
    ASSERT_EQ(swapped.size(), CnnEnergy::kNumChannels * moved.size());
    for (size_t i = 0; i < moved.size(); ++i) {
      // Each pose changes every channel, by more than the tolerance below.
      ASSERT_GT(std::abs(f_moved[i] - f_reference),
                1e-5 * (1.0 + std::abs(f_reference)))
          << kCnnChannelNames[c] << " pose " << i;
      for (int s = 0; s < CnnEnergy::kNumChannels; ++s) {
        const double expected = s == c ? f_moved[i] : f_reference;
        EXPECT_NEAR(swapped[s * moved.size() + i], expected,
                    1e-6 * (1.0 + std::abs(expected)))
            << "network reads " << kCnnChannelNames[c] << ", swapped "
            << kCnnChannelNames[s] << ", pose " << i;
      }
    }
  }
}

TEST_F(ChannelSwapTest, TheReferenceItselfGivesItsEnergyInEveryChannel) {
  Rng rng(3);
  CnnEnergy energy(std::make_shared<EnergyNetwork>(SmallCnnArchitecture(), rng),
                   CnnEnergyConfig());
  const double f = energy.Evaluate(frame_.observation(), frame_.truth);
  const std::vector<double> swapped = ChannelSwapEnergies(
      energy, frame_.observation(), frame_.truth, {frame_.truth});
  ASSERT_EQ(swapped.size(), static_cast<size_t>(CnnEnergy::kNumChannels));
  for (const double g : swapped) EXPECT_NEAR(g, f, 1e-5 * (1.0 + std::abs(f)));
  EXPECT_TRUE(
      ChannelSwapEnergies(energy, frame_.observation(), frame_.truth, {})
          .empty());
}

TEST_F(ChannelSwapTest, ClearingAChannelOutsideTheRenderKeepsItInside) {
  constexpr int kRenderedMask = 2, kProbability = 4;
  const Pose turned = Moved()[0];
  const std::vector<Pose> poses = {frame_.truth, turned};
  // A network that does not read the probability does not see it cleared.
  CnnEnergy depth_only(NetworkReadingOnly(0), CnnEnergyConfig());
  const std::vector<double> f_depth =
      depth_only.EvaluateBatch(frame_.observation(), poses);
  const std::vector<double> cleared_depth =
      EnergiesWithChannelClearedOutsideRender(depth_only, frame_.observation(),
                                              poses, kProbability, -1.0f);
  ASSERT_EQ(cleared_depth.size(), 2u);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(cleared_depth[i], f_depth[i],
                1e-6 * (1 + std::abs(f_depth[i])));
  // The frame's probability is the object's visible mask: -1 outside the
  // truth's render already, so clearing it there changes nothing; outside
  // the turned pose's render it holds the object's pixels, which clearing
  // removes.
  CnnEnergy probability_only(NetworkReadingOnly(kProbability),
                             CnnEnergyConfig());
  const std::vector<double> f =
      probability_only.EvaluateBatch(frame_.observation(), poses);
  const std::vector<double> cleared = EnergiesWithChannelClearedOutsideRender(
      probability_only, frame_.observation(), poses, kProbability, -1.0f);
  EXPECT_NEAR(cleared[0], f[0], 1e-6 * (1 + std::abs(f[0])));
  EXPECT_GT(std::abs(cleared[1] - f[1]), 1e-5 * (1 + std::abs(f[1])));
  // The mask itself is -1 wherever it is cleared.
  CnnEnergy mask_only(NetworkReadingOnly(kRenderedMask), CnnEnergyConfig());
  const std::vector<double> f_mask =
      mask_only.EvaluateBatch(frame_.observation(), poses);
  const std::vector<double> cleared_mask =
      EnergiesWithChannelClearedOutsideRender(mask_only, frame_.observation(),
                                              poses, kRenderedMask, -1.0f);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(cleared_mask[i], f_mask[i], 1e-6 * (1 + std::abs(f_mask[i])));
  EXPECT_THROW(EnergiesWithChannelClearedOutsideRender(
                   mask_only, frame_.observation(), poses, 6, -1.0f),
               Error);
}

}  // namespace
}  // namespace posesynth

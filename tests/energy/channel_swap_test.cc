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

TEST_F(ChannelSwapTest, SetsAChannelInsideOrOutsideTheRenderOnly) {
  constexpr int kRenderedMask = 2, kProbability = 4, kCoordinates = 5;
  const std::vector<Pose> poses = {frame_.truth, Moved()[0]};
  const auto set = [&](CnnEnergy& energy, int channel, float value,
                       RenderRegion region) {
    return energy.NetworkEnergies(WithChannelSet(
        energy.MakeInput(frame_.observation(), poses), channel, value, region));
  };
  const auto expect_near = [](double a, double b, const char* what) {
    EXPECT_NEAR(a, b, 1e-6 * (1 + std::abs(b))) << what;
  };
  const auto expect_apart = [](double a, double b, const char* what) {
    EXPECT_GT(std::abs(a - b), 1e-5 * (1 + std::abs(b))) << what;
  };
  // A network that does not read the probability does not see it set.
  CnnEnergy depth_only(NetworkReadingOnly(0), CnnEnergyConfig());
  const std::vector<double> f_depth =
      depth_only.EvaluateBatch(frame_.observation(), poses);
  const std::vector<double> depth_set =
      set(depth_only, kProbability, -1.0f, RenderRegion::kOutside);
  ASSERT_EQ(depth_set.size(), 2u);
  for (int i = 0; i < 2; ++i) expect_near(depth_set[i], f_depth[i], "depth");
  // The frame's probability is the object's visible mask: -1 outside the
  // truth's render, so clearing it there changes nothing; the turned pose's
  // render misses object pixels, so there it does.
  CnnEnergy probability_only(NetworkReadingOnly(kProbability),
                             CnnEnergyConfig());
  const std::vector<double> f_probability =
      probability_only.EvaluateBatch(frame_.observation(), poses);
  const std::vector<double> outside =
      set(probability_only, kProbability, -1.0f, RenderRegion::kOutside);
  expect_near(outside[0], f_probability[0], "probability outside, truth");
  expect_apart(outside[1], f_probability[1], "probability outside, turned");
  // The coordinate channel is 0 wherever nothing is rendered, so setting it
  // to 0 outside changes nothing; inside, the band without depth has no
  // forest coordinates (1), so setting it to 0 there does.
  CnnEnergy coordinates_only(NetworkReadingOnly(kCoordinates),
                             CnnEnergyConfig());
  const std::vector<double> f_coordinates =
      coordinates_only.EvaluateBatch(frame_.observation(), poses);
  const std::vector<double> coordinates_outside =
      set(coordinates_only, kCoordinates, 0.0f, RenderRegion::kOutside);
  const std::vector<double> coordinates_inside =
      set(coordinates_only, kCoordinates, 0.0f, RenderRegion::kInside);
  for (int i = 0; i < 2; ++i) {
    expect_near(coordinates_outside[i], f_coordinates[i],
                "coordinates outside");
    expect_apart(coordinates_inside[i], f_coordinates[i], "coordinates inside");
  }
  // The mask itself is +1 inside and -1 outside.
  CnnEnergy mask_only(NetworkReadingOnly(kRenderedMask), CnnEnergyConfig());
  const std::vector<double> f_mask =
      mask_only.EvaluateBatch(frame_.observation(), poses);
  const std::vector<double> mask_inside =
      set(mask_only, kRenderedMask, 1.0f, RenderRegion::kInside);
  const std::vector<double> mask_outside =
      set(mask_only, kRenderedMask, -1.0f, RenderRegion::kOutside);
  for (int i = 0; i < 2; ++i) {
    expect_near(mask_inside[i], f_mask[i], "mask inside");
    expect_near(mask_outside[i], f_mask[i], "mask outside");
  }
  EXPECT_THROW(set(mask_only, 6, -1.0f, RenderRegion::kInside), Error);
}

}  // namespace
}  // namespace posesynth

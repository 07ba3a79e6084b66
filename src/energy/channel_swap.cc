#include "posesynth/energy/channel_swap.h"

#include <algorithm>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

std::vector<double> ChannelSwapEnergies(CnnEnergy& energy,
                                        const Observation& observation,
                                        const Pose& reference,
                                        const std::vector<Pose>& poses) {
  constexpr int kChannels = CnnEnergy::kNumChannels;
  const size_t n = poses.size();
  if (n == 0) return {};
  const CnnInput base = energy.MakeInput(observation, {reference});
  const CnnInput moved = energy.MakeInput(observation, poses);
  const size_t plane = static_cast<size_t>(base.size_px) * base.size_px;
  // One batch: entry c * n + i is H_0's image with plane c of H_i's.
  CnnInput swapped(static_cast<int>(kChannels * n), kChannels, base.size_px);
  for (int c = 0; c < kChannels; ++c) {
    for (size_t i = 0; i < n; ++i) {
      float* image = swapped.Image(static_cast<int>(c * n + i));
      std::copy(base.Image(0), base.Image(0) + base.ImageSize(), image);
      const float* source = moved.Image(static_cast<int>(i)) + c * plane;
      std::copy(source, source + plane, image + c * plane);
    }
  }
  return energy.NetworkEnergies(swapped);
}

CnnInput WithChannelSet(CnnInput input, int channel, float value,
                        RenderRegion region) {
  constexpr int kRenderedMask = 2;
  if (channel < 0 || channel >= CnnEnergy::kNumChannels) {
    throw Error("WithChannelSet: channel " + std::to_string(channel) +
                " is not one of 0..5");
  }
  for (int k = 0; k < input.batch; ++k) {
    for (int row = 0; row < input.size_px; ++row) {
      for (int col = 0; col < input.size_px; ++col) {
        const float mask = input.at(k, kRenderedMask, row, col);
        const bool in_region =
            region == RenderRegion::kInside ? mask > 0.0f : mask < 0.0f;
        if (in_region) input.at(k, channel, row, col) = value;
      }
    }
  }
  return input;
}

}  // namespace posesynth

#pragma once

#include <array>
#include <vector>

#include "posesynth/core/pose.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/energy/energy.h"

namespace posesynth {

// CnnEnergy's six input channels, in its order.
inline constexpr std::array<const char*, CnnEnergy::kNumChannels>
    kCnnChannelNames = {"observed_depth", "rendered_depth", "rendered_mask",
                        "depth_mask",     "probability",    "coordinates"};

// Which input channel carries a change of the learned energy between a
// reference pose H_0 and poses H_i (posesynth_probe_energy's channel swaps):
// the networks' energy on H_0's input with one channel c taken from H_i's,
//   g_c(H_i) = 1/n sum_n f_n(x(H_0) with channel c := x_c(H_i)),
// for c = 0..5. g_c(H_0) = f(H_0) for every c; where channel c alone carries
// f's change from H_0 to H_i, g_c(H_i) - g_c(H_0) is f(H_i) - f(H_0) and the
// other channels' stay 0 (the network is not additive over channels: the
// sum over c of the changes need not be f's). The Brachmann term of residual
// weights (alpha E_B) is left out: it reads no channel.
// Channel-major: g_c(H_i) at index c * poses.size() + i.
std::vector<double> ChannelSwapEnergies(CnnEnergy& energy,
                                        const Observation& observation,
                                        const Pose& reference,
                                        const std::vector<Pose>& poses);

// Where WithChannelSet sets a channel: the window pixels the pose's
// rendered mask (channel 2) covers (> 0) or those it does not (< 0).
enum class RenderRegion { kInside, kOutside };

// `input` (CnnEnergy::MakeInput's) with channel `channel` set to `value` in
// `region` of each pose's render, the other channels as they are; the
// networks' energies on it (CnnEnergy::NetworkEnergies) say what f reads of
// that channel there. Outside, for the probability (channel 4) and value
// -1: f without the forest's evidence beyond the silhouette, where
// Brachmann's energy reads nothing; inside, the probability at +1 or the
// coordinates (channel 5) at 0: f as if the forest were right on the
// silhouette. Throws posesynth::Error for a channel outside 0..5.
CnnInput WithChannelSet(CnnInput input, int channel, float value,
                        RenderRegion region);

}  // namespace posesynth

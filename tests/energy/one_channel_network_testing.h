#pragma once

// Small random energy networks for the channel-swap tests, one of them
// reading a single input channel: its energy depends on that channel only,
// so a swap of that channel carries the whole change and a swap of any
// other none.

#include <memory>
#include <vector>

#include "posesynth/cnn/energy_network.h"
#include "posesynth/core/rng.h"
#include "posesynth/energy/cnn_energy.h"

namespace posesynth {
namespace testing {

inline CnnArchitecture SmallCnnArchitecture() {
  CnnArchitecture architecture;
  architecture.input_size_px = 24;
  architecture.conv1 = architecture.conv2 = architecture.conv3 = 3;
  architecture.conv4 = architecture.fc1 = architecture.fc2 = 4;
  return architecture;
}

// A random SmallCnnArchitecture network whose first convolution reads
// channel `channel` alone (its C1 weights on the other input channels are
// zero), its output layer scaled as training starts (Sec. 4.2).
inline std::shared_ptr<EnergyNetwork> NetworkReadingOnly(int channel) {
  const CnnArchitecture architecture = SmallCnnArchitecture();
  Rng rng(5);
  auto network = std::make_shared<EnergyNetwork>(architecture, rng);
  std::vector<float> parameters = network->Parameters();
  // C1's weight comes first: conv1 x 6 x 3 x 3.
  for (int out = 0; out < architecture.conv1; ++out) {
    for (int in = 0; in < CnnEnergy::kNumChannels; ++in) {
      if (in == channel) continue;
      for (int k = 0; k < 9; ++k) {
        parameters[(out * CnnEnergy::kNumChannels + in) * 9 + k] = 0.0f;
      }
    }
  }
  network->SetParameters(parameters);
  network->ScaleOutputLayer(1000.0);
  return network;
}

}  // namespace testing
}  // namespace posesynth

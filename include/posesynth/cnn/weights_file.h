#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "posesynth/cnn/cnn_architecture.h"

namespace posesynth {

// What a weights file says about the weights it holds.
struct WeightsHeader {
  CnnArchitecture architecture;
  std::string training_config;  // free text, e.g. the trainer's flags
  uint64_t seed = 0;            // the seed of the run that made them
};

// The energy network's weights on disk (little-endian binary):
//   "PSCNNWTS" (8 bytes), uint32 version (1),
//   int32 x 8: input_channels input_size_px conv1 conv2 conv3 conv4 fc1 fc2,
//   uint64 seed, uint32 n + n bytes of training_config,
//   uint64 count (= architecture.NumParameters()), count float32 values in
//   EnergyNetwork::Parameters() order, "PSEND" (5 bytes).
// Reading refuses, with a posesynth::Error naming `name` and the problem,
// a wrong magic or version, an invalid architecture, a count that does not
// match it, a truncated block and a missing end mark.
struct WeightsBlock {
  WeightsHeader header;
  std::vector<float> parameters;
};

void WriteWeights(std::ostream& out, const WeightsBlock& block);
WeightsBlock ReadWeights(std::istream& in, const std::string& name);

// Whole files; the write goes to path + ".tmp" and is renamed onto path, so
// that a reader never sees half a file.
void WriteWeightsFile(const std::string& path, const WeightsBlock& block);
WeightsBlock ReadWeightsFile(const std::string& path);

}  // namespace posesynth

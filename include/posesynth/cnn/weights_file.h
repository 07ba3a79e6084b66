#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "posesynth/cnn/cnn_architecture.h"

namespace posesynth {

// How CnnEnergy scales the two depth channels it feeds the network. The
// paper (Krull et al. 2015, Sec. 3.3) gives them in millimetres, D - t_z.
// posesynth's choice (configs/*.flags, docs/cnn_energy.md) divides them by
// the object's diameter and clips them,
//   c = clamp((D - t_z) / diameter_mm, -depth_clip_diameters,
//             +depth_clip_diameters),
// so that they enter C1 on the scale of the other four channels (+-1)
// instead of +-1000 against first-layer weights of about +-0.14, which
// saturates C1's tanh before any training.
//
// Supersampling (posesynth's, docs/cnn_energy_probe.md): the paper samples the
// window on the S x S input grid, one image pixel per input pixel (nearest
// neighbour), so that a motion of a fraction of an input pixel changes the
// input in jumps and the energy is rough at the scale continuous refinement
// works on. With supersampling k each input pixel is the mean of the k x k
// samples of the same window on a kS x kS grid (rendered at kS x kS): a box
// filter, so that edges and depths enter as fractions. k = 1: the paper.
struct CnnInputEncoding {
  double depth_clip_diameters = 0.0;  // 0: the paper's millimetres
  int supersampling = 1;

  static constexpr int kMaxSupersampling = 8;

  bool depth_in_millimetres() const { return depth_clip_diameters == 0.0; }
  // Throws posesynth::Error on a negative or non-finite clip, or a
  // supersampling outside 1..kMaxSupersampling.
  void Validate() const;
  std::string ToString() const;
  bool operator==(const CnnInputEncoding& other) const {
    return depth_clip_diameters == other.depth_clip_diameters &&
           supersampling == other.supersampling;
  }
};

// What a weights file says about the weights it holds.
struct WeightsHeader {
  CnnArchitecture architecture;
  CnnInputEncoding input_encoding;  // the inputs the weights were trained on
  // posesynth's residual energy (docs/cnn_energy.md): the network learns a
  // correction to Brachmann's energy E_B (BrachmannEnergy),
  //   E(H) = brachmann_weight E_B(H) + f(x, r(H); theta),
  // so that a network whose output is flat leaves Brachmann's ranking. 0:
  // the paper's energy, f alone.
  double brachmann_weight = 0.0;
  std::string training_config;  // free text, e.g. the trainer's flags
  uint64_t seed = 0;            // the seed of the run that made them
};

// The energy network's weights on disk (little-endian binary):
//   "PSCNNWTS" (8 bytes), uint32 version (4),
//   int32 x 8: input_channels input_size_px conv1 conv2 conv3 conv4 fc1 fc2,
//   double depth_clip_diameters (the input encoding; absent in version 1,
//   whose files load with the paper's millimetres),
//   double brachmann_weight (absent before version 3: 0, the paper's),
//   uint32 architecture.global_pool (absent before version 4: 0, the
//   paper's max),
//   uint64 seed, uint32 n + n bytes of training_config,
//   uint64 count (= architecture.NumParameters()), count float32 values in
//   EnergyNetwork::Parameters() order, "PSEND" (5 bytes).
// Reading refuses, with a posesynth::Error naming `name` and the problem,
// a wrong magic or version, an invalid architecture or input encoding, a
// negative or non-finite brachmann_weight, an unknown global pool, a count that
// does not match the architecture, a truncated block and a missing end mark.
struct WeightsBlock {
  WeightsHeader header;
  std::vector<float> parameters;
};

// Throws posesynth::Error unless weight is finite and >= 0.
void ValidateBrachmannWeight(double weight);

void WriteWeights(std::ostream& out, const WeightsBlock& block);
WeightsBlock ReadWeights(std::istream& in, const std::string& name);

// Whole files; the write goes to path + ".partial" and is renamed onto path, so
// that a reader never sees half a file.
void WriteWeightsFile(const std::string& path, const WeightsBlock& block);
WeightsBlock ReadWeightsFile(const std::string& path);

}  // namespace posesynth

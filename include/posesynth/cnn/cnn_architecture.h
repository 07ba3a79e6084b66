#pragma once

#include <cstdint>
#include <string>

namespace posesynth {

// How C4's maps become conv4 features. The paper takes their maximum over
// the image; posesynth's choice (configs/*.flags, docs/cnn_energy.md) can
// take their mean instead,
//   g_c = 1/|P| sum_{p in P} tanh(C4_c(p)),
// a sum over the window as Brachmann's energy is: a feature can then say
// what share of the window agrees with the rendering, where the maximum says
// only whether one place does.
enum class GlobalPool { kMax = 0, kMean = 1 };

// "max" or "mean"; ParseGlobalPool throws posesynth::Error on anything else.
const char* GlobalPoolName(GlobalPool pool);
GlobalPool ParseGlobalPool(const std::string& name);

// The layer widths and input size of the energy network of Krull et al.
// 2015, Sec. 3.3 (defaults are the paper's):
//   C1 conv 3x3 x input_channels -> conv1, tanh
//   C2 conv 3x3 -> conv2, tanh, 2x2 max-pool with stride 2
//   C3 conv 3x3 -> conv3, tanh
//   C4 conv 3x3 -> conv4, tanh, pooled over the remaining image (global_pool)
//   F1 fully connected -> fc1, tanh;  F2 -> fc2, tanh;  F3 -> 1 (the energy)
// All convolutions are "valid" (no padding), so a side of n pixels leaves
// floor((n - 4) / 2) - 4 pixels before the global pool: n >= 14.
struct CnnArchitecture {
  int input_channels = 6;
  int input_size_px = 100;  // the input is input_size_px x input_size_px
  int conv1 = 128;
  int conv2 = 128;
  int conv3 = 128;
  int conv4 = 256;
  int fc1 = 256;
  int fc2 = 256;
  GlobalPool global_pool = GlobalPool::kMax;

  // The widest layer Validate accepts: far beyond any trainable network, and
  // small enough that NumParameters cannot overflow.
  static constexpr int kMaxWidth = 1 << 16;
  // Throws posesynth::Error naming the bad value: a width outside
  // [1, kMaxWidth], an input below 14 px.
  void Validate() const;
  // Weights plus biases of all seven layers:
  //   sum over conv layers (9 c_in + 1) c_out + sum over fc (n_in + 1) n_out.
  int64_t NumParameters() const;
  // Multiply-adds of one forward pass times two (FLOP).
  double ForwardFlop() const;
  std::string ToString() const;

  bool operator==(const CnnArchitecture& other) const;
  bool operator!=(const CnnArchitecture& other) const {
    return !(*this == other);
  }
};

}  // namespace posesynth

#pragma once

#include <vector>

namespace posesynth {

// A batch of network inputs as plain floats, so that code outside the cnn
// module builds and keeps them without torch: batch x channels x size x size
// in row-major (NCHW) order. For the CNN energy, entry k is the six-channel
// image of the k-th pose (Krull et al. 2015, Sec. 3.3).
struct CnnInput {
  int batch = 0;
  int channels = 0;
  int size_px = 0;
  std::vector<float> values;

  CnnInput() = default;
  CnnInput(int batch_size, int num_channels, int side_px)
      : batch(batch_size),
        channels(num_channels),
        size_px(side_px),
        values(
            static_cast<size_t>(batch_size) * num_channels * side_px * side_px,
            0.0f) {}

  size_t ImageSize() const {
    return static_cast<size_t>(channels) * size_px * size_px;
  }
  float* Image(int k) { return values.data() + k * ImageSize(); }
  const float* Image(int k) const { return values.data() + k * ImageSize(); }
  float& at(int k, int channel, int row, int col) {
    return values[((static_cast<size_t>(k) * channels + channel) * size_px +
                   row) *
                      size_px +
                  col];
  }
  float at(int k, int channel, int row, int col) const {
    return values[((static_cast<size_t>(k) * channels + channel) * size_px +
                   row) *
                      size_px +
                  col];
  }
};

}  // namespace posesynth

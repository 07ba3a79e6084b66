#pragma once

#include <memory>
#include <string>
#include <vector>

#include "posesynth/cnn/cnn_architecture.h"
#include "posesynth/cnn/cnn_input.h"
#include "posesynth/cnn/weights_file.h"
#include "posesynth/core/rng.h"

namespace posesynth {

// The arithmetic of EnergyNetwork::Forward.
enum class CnnPrecision {
  // Weights, activations and sums in float32 (the default; training, the
  // tests and every shipped result use it).
  kFloat32,
  // Opt-in: the convolutions C2..C4 (97% of the FLOP) read weights and
  // activations rounded to bfloat16 (8 significant bits) and sum in float32
  // (oneDNN on AVX512-BF16); C1 and the fully connected layers stay
  // float32. Changes the energies by a small relative amount
  // (docs/performance.md).
  kBFloat16,
};

// The CNN f(x, r(H); theta) of Krull et al. 2015, Sec. 3.3, whose single
// output is the energy E(H, x; theta) (Eq. 2). Layers as CnnArchitecture
// describes; tanh after every convolution and every hidden fully connected
// layer, none after the output. libtorch (float32 unless
// SetForwardPrecision says otherwise, CPU, channels_last, oneDNN where
// compiled in) stays behind this interface.
//
// Parameters() order: for each layer C1 C2 C3 C4 F1 F2 F3, its weight
// (conv: out x in x 3 x 3; fc: out x in, row-major) and then its bias.
//
// Training (Sec. 3.4): AccumulateGradient adds d(sum_k w_k E_k)/d theta for
// a weighted batch to a gradient buffer, so that the maximum-likelihood
// gradient  dE(H_gt) - (1/N) sum_k dE(H_k)  is one call with weights
// (+1, -1/N, ..., -1/N); SgdStep then sets theta <- theta - rate * buffer.
class EnergyNetwork {
 public:
  // Random weights, drawn from rng as PyTorch's default initialisation:
  // weights and biases ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
  // max_batch bounds how many inputs one forward pass takes (bigger
  // batches are split, which bounds memory at 100x100 inputs).
  EnergyNetwork(const CnnArchitecture& architecture, Rng& rng,
                int max_batch = 32);
  // Loads weights written by Save; throws posesynth::Error on a bad file.
  static EnergyNetwork Load(const std::string& path, int max_batch = 32);
  ~EnergyNetwork();
  EnergyNetwork(EnergyNetwork&&) noexcept;
  EnergyNetwork& operator=(EnergyNetwork&&) noexcept;

  const CnnArchitecture& architecture() const;
  int64_t num_parameters() const;
  // The header of the file this network was loaded from, or the one given
  // to SetHeader (Save writes it).
  const WeightsHeader& header() const;
  void SetHeader(const std::string& training_config, uint64_t seed);
  // The inputs these weights expect (recorded in the file by Save).
  void SetInputEncoding(const CnnInputEncoding& encoding);
  // The weight of Brachmann's energy in the residual energy these weights
  // complete (WeightsHeader::brachmann_weight; recorded by Save). Throws
  // posesynth::Error on a negative or non-finite weight.
  void SetBrachmannWeight(double weight);

  // The seven layers' names, C1 C2 C3 C4 F1 F2 F3, in Parameters() order.
  static const std::vector<std::string>& LayerNames();
  static constexpr int kNumLayers = 7;
  static constexpr int kNumHiddenLayers = 6;  // the layers with a tanh

  // The energies of all inputs (one per batch entry). Throws
  // posesynth::Error when the input's channels or size differ from the
  // architecture's.
  std::vector<double> Forward(const CnnInput& input) const;

  // Whether kBFloat16 is fast here: the installed libtorch has oneDNN and
  // the CPU has AVX512-BF16 (detected at run time).
  static bool BFloat16Supported();
  // The arithmetic of Forward (AccumulateGradient and SaturatedShare stay
  // float32). Throws posesynth::Error for kBFloat16 where
  // !BFloat16Supported() (it would be emulated, several times slower).
  void SetForwardPrecision(CnnPrecision precision);
  CnnPrecision forward_precision() const;

  // Adds d(sum_k weights[k] E_k)/d theta to the gradient buffer and returns
  // the energies E_k. With `saturated_share`, also sets it to
  // SaturatedShare(input, kSaturation) of the same forward pass.
  std::vector<double> AccumulateGradient(
      const CnnInput& input, const std::vector<double>& weights,
      std::vector<double>* saturated_share = nullptr);
  void ZeroGradient();
  std::vector<float> Gradient() const;  // Parameters() order
  // The L2 norm of the gradient buffer per layer (weight and bias), C1..F3.
  std::vector<double> GradientNorms() const;
  // theta <- theta - learning_rate * gradient buffer (Sec. 4.2). Returns
  // the norm of the step taken per layer, C1..F3.
  std::vector<double> SgdStep(double learning_rate);
  // posesynth's layer-normalised step (after You et al. 2017, LARS): each
  // layer l (weight and bias together) moves by the same share of its norm,
  //   theta_l <- theta_l - rate * (|theta_l| / |g_l|) * g_l,
  // so |step_l| = rate |theta_l| whatever the energy's scale. With the
  // paper's last layer x1000 the plain step's hidden-layer gradients are
  // ~1000 times the output layer's, and one SGD step saturates the tanh
  // units (docs/cnn_energy.md). A layer without gradient stays. Returns the
  // norm of the step taken per layer.
  std::vector<double> LayerNormalizedStep(double rate);

  // For each hidden layer C1..C4, F1, F2: the share of its tanh outputs
  // over the whole batch with |tanh| > saturation (0.99: the gradient
  // through the unit is below 2% of its unsaturated value).
  static constexpr double kSaturation = 0.99;
  std::vector<double> SaturatedShare(const CnnInput& input,
                                     double saturation = kSaturation) const;

  std::vector<float> Parameters() const;
  // Throws posesynth::Error on a wrong count.
  void SetParameters(const std::vector<float>& parameters);
  // Multiplies the output layer's weights and bias by factor (Sec. 4.2:
  // "the random weights of the last layer were multiplied by factor 1000").
  void ScaleOutputLayer(double factor);

  void Save(const std::string& path) const;

 private:
  struct Impl;
  explicit EnergyNetwork(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace posesynth

#include "posesynth/cnn/energy_network.h"

#include <torch/torch.h>

#include <cmath>

#include "posesynth/cnn/vector_tanh.h"
#include "posesynth/core/error.h"
#include "torch_errors.h"

namespace posesynth {
namespace {

constexpr int kNumConvLayers = 4;

struct LayerShape {
  std::vector<int64_t> weight;
  int64_t fan_in;
  int64_t out;
};

std::vector<LayerShape> LayerShapes(const CnnArchitecture& a) {
  const int64_t conv_in[kNumConvLayers] = {a.input_channels, a.conv1, a.conv2,
                                           a.conv3};
  const int64_t conv_out[kNumConvLayers] = {a.conv1, a.conv2, a.conv3, a.conv4};
  std::vector<LayerShape> shapes;
  for (int i = 0; i < kNumConvLayers; ++i) {
    shapes.push_back(
        {{conv_out[i], conv_in[i], 3, 3}, 9 * conv_in[i], conv_out[i]});
  }
  const int64_t fc_in[3] = {a.conv4, a.fc1, a.fc2};
  const int64_t fc_out[3] = {a.fc1, a.fc2, 1};
  for (int i = 0; i < 3; ++i) {
    shapes.push_back({{fc_out[i], fc_in[i]}, fc_in[i], fc_out[i]});
  }
  return shapes;
}

// Saturated tanh outputs per hidden layer, summed over the chunks of a
// batch (EnergyNetwork::SaturatedShare).
class SaturationCount {
 public:
  void Add(const std::vector<torch::Tensor>& hidden, double saturation) {
    torch::NoGradGuard no_grad;
    for (int layer = 0; layer < EnergyNetwork::kNumHiddenLayers; ++layer) {
      saturated_[layer] +=
          (hidden[layer].abs() > saturation).sum().item<double>();
      units_[layer] += static_cast<double>(hidden[layer].numel());
    }
  }
  std::vector<double> Shares() const {
    std::vector<double> shares(EnergyNetwork::kNumHiddenLayers, 0.0);
    for (int layer = 0; layer < EnergyNetwork::kNumHiddenLayers; ++layer) {
      if (units_[layer] > 0.0)
        shares[layer] = saturated_[layer] / units_[layer];
    }
    return shares;
  }

 private:
  std::vector<double> saturated_ =
      std::vector<double>(EnergyNetwork::kNumHiddenLayers, 0.0);
  std::vector<double> units_ =
      std::vector<double>(EnergyNetwork::kNumHiddenLayers, 0.0);
};

}  // namespace

struct EnergyNetwork::Impl {
  CnnArchitecture architecture;
  WeightsHeader header;
  int max_batch = 32;
  // Weight and bias of each layer, leaves of the autograd graph; the
  // convolution weights in channels_last layout (10-30% faster, DESIGN.md).
  std::vector<torch::Tensor> parameters;
  CnnPrecision precision = CnnPrecision::kFloat32;
  std::vector<torch::Tensor> conv_bfloat16;  // see RefreshReducedCopies

  void Allocate() {
    for (const LayerShape& shape : LayerShapes(architecture)) {
      torch::Tensor weight = torch::zeros(shape.weight);
      if (shape.weight.size() == 4) {
        weight = weight.contiguous(torch::MemoryFormat::ChannelsLast);
      }
      parameters.push_back(weight.set_requires_grad(true));
      parameters.push_back(torch::zeros({shape.out}).set_requires_grad(true));
    }
  }

  // x: n x C x S x S (channels_last) -> n energies. With `hidden`, the
  // six tanh outputs C1..C4, F1, F2 are appended to it.
  torch::Tensor Forward(const torch::Tensor& x,
                        std::vector<torch::Tensor>* hidden = nullptr) const {
    return Head(Convolutions(x, hidden), hidden);
  }

  // Forward in forward_precision. With kBFloat16: C1 in float32 (6 input
  // channels, 3% of the FLOP; in bfloat16 it was slower and further from
  // float32, docs/performance.md), its tanh rounded to bfloat16, C2..C4 on
  // the bfloat16 copies of their weights (oneDNN sums in float32), and the
  // head in float32 again.
  torch::Tensor ForwardInPrecision(const torch::Tensor& x) const {
    if (precision == CnnPrecision::kFloat32) return Forward(x);
    const auto& p = parameters;
    const auto& b = conv_bfloat16;  // C2..C4: weight, bias
    torch::Tensor h = Tanh(torch::conv2d(x, p[0], p[1])).to(torch::kBFloat16);
    // The pools before their tanh, as Convolutions without `hidden`.
    h = torch::tanh(
        torch::max_pool2d(torch::conv2d(h, b[0], b[1]), {2, 2}, {2, 2}));
    h = torch::tanh(torch::conv2d(h, b[2], b[3]));
    h = PoolOverImage(torch::conv2d(h, b[4], b[5]), /*tanh_done=*/false);
    return Head(h.to(torch::kFloat32), nullptr);
  }

  // tanh of an activation that nothing else refers to: in place by
  // TanhInPlace (cnn/vector_tanh.h; 7 times faster than torch's Sleef AVX2
  // tanh here) where no gradient flows through it, torch's tanh with its
  // backward otherwise.
  static torch::Tensor Tanh(torch::Tensor h) {
    if (h.requires_grad() || h.scalar_type() != torch::kFloat32 ||
        !h.is_non_overlapping_and_dense()) {
      return torch::tanh(h);
    }
    TanhInPlace(h.data_ptr<float>(), h.numel());
    return h;
  }

  // C4's pre-activations c (n x conv4 x S x S) -> n x conv4 features, or
  // C4's tanh maps where tanh_done. tanh is increasing, so max_p tanh(c_p) =
  // tanh(max_p c_p): the max-pool takes tanh of the conv4 maxima only; the
  // mean-pool needs every tanh first.
  torch::Tensor PoolOverImage(torch::Tensor c, bool tanh_done) const {
    if (architecture.global_pool == GlobalPool::kMax) {
      torch::Tensor m = torch::amax(c, {2, 3});
      return tanh_done ? m : Tanh(m);
    }
    return (tanh_done ? c : Tanh(c)).mean({2, 3});
  }

  // C1..C4 and the pools: n x C x S x S -> n x conv4 (float32). Without
  // `hidden` (which holds the whole tanh maps) C2 pools first and takes tanh
  // of a quarter of its outputs (max and tanh commute, as in PoolOverImage).
  torch::Tensor Convolutions(const torch::Tensor& x,
                             std::vector<torch::Tensor>* hidden) const {
    const auto& p = parameters;
    if (!hidden) {
      torch::Tensor h = Tanh(torch::conv2d(x, p[0], p[1]));
      h = Tanh(torch::max_pool2d(torch::conv2d(h, p[2], p[3]), {2, 2}, {2, 2}));
      h = Tanh(torch::conv2d(h, p[4], p[5]));
      return PoolOverImage(torch::conv2d(h, p[6], p[7]), /*tanh_done=*/false);
    }
    auto keep = [hidden](const torch::Tensor& h) {
      hidden->push_back(h);
      return h;
    };
    torch::Tensor h = keep(torch::tanh(torch::conv2d(x, p[0], p[1])));
    h = keep(torch::tanh(torch::conv2d(h, p[2], p[3])));
    h = torch::max_pool2d(h, {2, 2}, {2, 2});
    h = keep(torch::tanh(torch::conv2d(h, p[4], p[5])));
    h = keep(torch::tanh(torch::conv2d(h, p[6], p[7])));
    return PoolOverImage(h, /*tanh_done=*/true);  // over the remaining image
  }

  // F1..F3 (float32): n x conv4 -> n energies.
  torch::Tensor Head(const torch::Tensor& features,
                     std::vector<torch::Tensor>* hidden) const {
    const auto& p = parameters;
    auto keep = [hidden](const torch::Tensor& h) {
      if (hidden) hidden->push_back(h);
      return h;
    };
    torch::Tensor h = keep(Tanh(torch::linear(features, p[8], p[9])));
    h = keep(Tanh(torch::linear(h, p[10], p[11])));
    return torch::linear(h, p[12], p[13]).squeeze(1);
  }

  // After every change of `parameters`: the bfloat16 copies of the weights
  // and biases of C2..C4 that kBFloat16 reads (none otherwise).
  void RefreshReducedCopies() {
    conv_bfloat16.clear();
    if (precision != CnnPrecision::kBFloat16) return;
    torch::NoGradGuard no_grad;
    for (int k = 2; k < 2 * kNumConvLayers; ++k) {
      conv_bfloat16.push_back(parameters[k].detach().to(torch::kBFloat16));
    }
  }

  // Sum of squares of a layer's weight and bias gradients (0 without one).
  double GradientSquaredNorm(int layer) const {
    double sum = 0.0;
    for (int k = 2 * layer; k < 2 * layer + 2; ++k) {
      if (parameters[k].grad().defined()) {
        sum += parameters[k].grad().square().sum().item<double>();
      }
    }
    return sum;
  }

  torch::Tensor InputTensor(const CnnInput& input) const {
    if (input.channels != architecture.input_channels ||
        input.size_px != architecture.input_size_px || input.batch < 0 ||
        input.values.size() != input.batch * input.ImageSize()) {
      throw Error("EnergyNetwork: input of " + std::to_string(input.batch) +
                  " x " + std::to_string(input.channels) + " x " +
                  std::to_string(input.size_px) + "^2 (" +
                  std::to_string(input.values.size()) +
                  " values) does not fit the network (" +
                  architecture.ToString() + ")");
    }
    return torch::from_blob(
        const_cast<float*>(input.values.data()),
        {input.batch, input.channels, input.size_px, input.size_px},
        torch::kFloat32);
  }
};

EnergyNetwork::EnergyNetwork(std::unique_ptr<Impl> impl)
    : impl_(std::move(impl)) {}

EnergyNetwork::EnergyNetwork(const CnnArchitecture& architecture, Rng& rng,
                             int max_batch)
    : impl_(std::make_unique<Impl>()) {
  architecture.Validate();
  if (max_batch <= 0) throw Error("EnergyNetwork: max_batch must be positive");
  impl_->architecture = architecture;
  impl_->header.architecture = architecture;
  impl_->max_batch = max_batch;
  TranslateTorchErrors("EnergyNetwork", [this] { impl_->Allocate(); });
  std::vector<float> values;
  values.reserve(architecture.NumParameters());
  for (const LayerShape& shape : LayerShapes(architecture)) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(shape.fan_in));
    int64_t weights = 1;
    for (int64_t d : shape.weight) weights *= d;
    for (int64_t i = 0; i < weights + shape.out; ++i) {
      values.push_back(static_cast<float>(rng.Uniform(-bound, bound)));
    }
  }
  SetParameters(values);
}

EnergyNetwork EnergyNetwork::Load(const std::string& path, int max_batch) {
  WeightsBlock block = ReadWeightsFile(path);
  Rng unused(0);
  EnergyNetwork network(block.header.architecture, unused, max_batch);
  network.SetParameters(block.parameters);
  network.impl_->header = block.header;
  return network;
}

EnergyNetwork::~EnergyNetwork() = default;
EnergyNetwork::EnergyNetwork(EnergyNetwork&&) noexcept = default;
EnergyNetwork& EnergyNetwork::operator=(EnergyNetwork&&) noexcept = default;

const CnnArchitecture& EnergyNetwork::architecture() const {
  return impl_->architecture;
}

int64_t EnergyNetwork::num_parameters() const {
  int64_t count = 0;
  for (const torch::Tensor& p : impl_->parameters) count += p.numel();
  return count;
}

const WeightsHeader& EnergyNetwork::header() const { return impl_->header; }

void EnergyNetwork::SetHeader(const std::string& training_config,
                              uint64_t seed) {
  impl_->header.training_config = training_config;
  impl_->header.seed = seed;
}

void EnergyNetwork::SetInputEncoding(const CnnInputEncoding& encoding) {
  encoding.Validate();
  impl_->header.input_encoding = encoding;
}

void EnergyNetwork::SetBrachmannWeight(double weight) {
  ValidateBrachmannWeight(weight);
  impl_->header.brachmann_weight = weight;
}

const std::vector<std::string>& EnergyNetwork::LayerNames() {
  static const std::vector<std::string> names = {"C1", "C2", "C3", "C4",
                                                 "F1", "F2", "F3"};
  return names;
}

std::vector<double> EnergyNetwork::Forward(const CnnInput& input) const {
  return TranslateTorchErrors("EnergyNetwork::Forward", [&] {
    const torch::Tensor x = impl_->InputTensor(input);
    torch::NoGradGuard no_grad;
    std::vector<double> energies;
    energies.reserve(input.batch);
    for (int64_t start = 0; start < input.batch; start += impl_->max_batch) {
      const int64_t n =
          std::min<int64_t>(impl_->max_batch, input.batch - start);
      const torch::Tensor chunk =
          x.narrow(0, start, n).contiguous(torch::MemoryFormat::ChannelsLast);
      const torch::Tensor out =
          impl_->ForwardInPrecision(chunk).to(torch::kFloat64);
      const double* values = out.data_ptr<double>();
      energies.insert(energies.end(), values, values + n);
    }
    return energies;
  });
}

bool EnergyNetwork::BFloat16Supported() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  return at::hasMKLDNN() && __builtin_cpu_supports("avx512bf16");
#else
  return false;
#endif
}

void EnergyNetwork::SetForwardPrecision(CnnPrecision precision) {
  TranslateTorchErrors("EnergyNetwork::SetForwardPrecision", [&] {
    if (precision == CnnPrecision::kBFloat16 && !BFloat16Supported()) {
      throw Error(
          "EnergyNetwork::SetForwardPrecision: bfloat16 needs a CPU with "
          "AVX512-BF16 and libtorch with oneDNN; this one has " +
          std::string(at::hasMKLDNN() ? "no AVX512-BF16" : "no oneDNN"));
    }
    impl_->precision = precision;
    impl_->RefreshReducedCopies();
  });
}

CnnPrecision EnergyNetwork::forward_precision() const {
  return impl_->precision;
}

std::vector<double> EnergyNetwork::AccumulateGradient(
    const CnnInput& input, const std::vector<double>& weights,
    std::vector<double>* saturated_share) {
  return TranslateTorchErrors("EnergyNetwork::AccumulateGradient", [&] {
    if (static_cast<int>(weights.size()) != input.batch) {
      throw Error("EnergyNetwork::AccumulateGradient: " +
                  std::to_string(weights.size()) + " weights for a batch of " +
                  std::to_string(input.batch));
    }
    const torch::Tensor x = impl_->InputTensor(input);
    std::vector<double> energies;
    energies.reserve(input.batch);
    SaturationCount count;
    for (int64_t start = 0; start < input.batch; start += impl_->max_batch) {
      const int64_t n =
          std::min<int64_t>(impl_->max_batch, input.batch - start);
      const torch::Tensor chunk =
          x.narrow(0, start, n).contiguous(torch::MemoryFormat::ChannelsLast);
      std::vector<torch::Tensor> hidden;
      const torch::Tensor out =
          impl_->Forward(chunk, saturated_share ? &hidden : nullptr);
      if (saturated_share) count.Add(hidden, kSaturation);
      const torch::Tensor w =
          torch::from_blob(const_cast<double*>(weights.data()) + start, {n},
                           torch::kFloat64)
              .to(torch::kFloat32);
      (out * w).sum().backward();
      const torch::Tensor values = out.detach().to(torch::kFloat64);
      energies.insert(energies.end(), values.data_ptr<double>(),
                      values.data_ptr<double>() + n);
    }
    if (saturated_share) *saturated_share = count.Shares();
    return energies;
  });
}

void EnergyNetwork::ZeroGradient() {
  TranslateTorchErrors("EnergyNetwork::ZeroGradient", [&] {
    for (torch::Tensor& p : impl_->parameters) {
      if (p.grad().defined()) p.mutable_grad().zero_();
    }
  });
}

std::vector<float> EnergyNetwork::Gradient() const {
  return TranslateTorchErrors("EnergyNetwork::Gradient", [&] {
    std::vector<float> gradient;
    gradient.reserve(num_parameters());
    for (const torch::Tensor& p : impl_->parameters) {
      if (!p.grad().defined()) {
        gradient.insert(gradient.end(), p.numel(), 0.0f);
        continue;
      }
      const torch::Tensor g = p.grad().contiguous();
      gradient.insert(gradient.end(), g.data_ptr<float>(),
                      g.data_ptr<float>() + g.numel());
    }
    return gradient;
  });
}

std::vector<double> EnergyNetwork::GradientNorms() const {
  return TranslateTorchErrors("EnergyNetwork::GradientNorms", [&] {
    std::vector<double> norms(kNumLayers);
    for (int layer = 0; layer < kNumLayers; ++layer) {
      norms[layer] = std::sqrt(impl_->GradientSquaredNorm(layer));
    }
    return norms;
  });
}

std::vector<double> EnergyNetwork::SgdStep(double learning_rate) {
  return TranslateTorchErrors("EnergyNetwork::SgdStep", [&] {
    torch::NoGradGuard no_grad;
    for (torch::Tensor& p : impl_->parameters) {
      if (p.grad().defined()) p.add_(p.grad(), -learning_rate);
    }
    impl_->RefreshReducedCopies();
    std::vector<double> steps = GradientNorms();
    for (double& step : steps) step *= std::abs(learning_rate);
    return steps;
  });
}

std::vector<double> EnergyNetwork::LayerNormalizedStep(double rate) {
  return TranslateTorchErrors("EnergyNetwork::LayerNormalizedStep", [&] {
    torch::NoGradGuard no_grad;
    std::vector<double> steps(kNumLayers, 0.0);
    for (int layer = 0; layer < kNumLayers; ++layer) {
      const double gradient_norm = std::sqrt(impl_->GradientSquaredNorm(layer));
      if (!(gradient_norm > 0.0) || !std::isfinite(gradient_norm)) continue;
      torch::Tensor& weight = impl_->parameters[2 * layer];
      torch::Tensor& bias = impl_->parameters[2 * layer + 1];
      const double norm = std::sqrt(weight.square().sum().item<double>() +
                                    bias.square().sum().item<double>());
      const double factor = rate * norm / gradient_norm;
      for (torch::Tensor* p : {&weight, &bias}) {
        if (p->grad().defined()) p->add_(p->grad(), -factor);
      }
      steps[layer] = factor * gradient_norm;
    }
    impl_->RefreshReducedCopies();
    return steps;
  });
}

std::vector<double> EnergyNetwork::SaturatedShare(const CnnInput& input,
                                                  double saturation) const {
  return TranslateTorchErrors("EnergyNetwork::SaturatedShare", [&] {
    const torch::Tensor x = impl_->InputTensor(input);
    torch::NoGradGuard no_grad;
    SaturationCount count;
    for (int64_t start = 0; start < input.batch; start += impl_->max_batch) {
      const int64_t n =
          std::min<int64_t>(impl_->max_batch, input.batch - start);
      std::vector<torch::Tensor> hidden;
      impl_->Forward(
          x.narrow(0, start, n).contiguous(torch::MemoryFormat::ChannelsLast),
          &hidden);
      count.Add(hidden, saturation);
    }
    return count.Shares();
  });
}

std::vector<float> EnergyNetwork::Parameters() const {
  return TranslateTorchErrors("EnergyNetwork::Parameters", [&] {
    std::vector<float> values;
    values.reserve(num_parameters());
    for (const torch::Tensor& p : impl_->parameters) {
      const torch::Tensor c = p.detach().contiguous();
      values.insert(values.end(), c.data_ptr<float>(),
                    c.data_ptr<float>() + c.numel());
    }
    return values;
  });
}

void EnergyNetwork::SetParameters(const std::vector<float>& parameters) {
  TranslateTorchErrors("EnergyNetwork::SetParameters", [&] {
    if (static_cast<int64_t>(parameters.size()) != num_parameters()) {
      throw Error(
          "EnergyNetwork::SetParameters: " + std::to_string(parameters.size()) +
          " values for " + std::to_string(num_parameters()) + " parameters");
    }
    torch::NoGradGuard no_grad;
    int64_t offset = 0;
    for (torch::Tensor& p : impl_->parameters) {
      const torch::Tensor source =
          torch::from_blob(const_cast<float*>(parameters.data()) + offset,
                           p.sizes(), torch::kFloat32);
      p.copy_(source);
      offset += p.numel();
    }
    impl_->RefreshReducedCopies();
  });
}

void EnergyNetwork::ScaleOutputLayer(double factor) {
  TranslateTorchErrors("EnergyNetwork::ScaleOutputLayer", [&] {
    torch::NoGradGuard no_grad;
    impl_->parameters[2 * kNumLayers - 2].mul_(factor);
    impl_->parameters[2 * kNumLayers - 1].mul_(factor);
    impl_->RefreshReducedCopies();
  });
}

void EnergyNetwork::Save(const std::string& path) const {
  WeightsBlock block;
  block.header = impl_->header;
  block.header.architecture = impl_->architecture;
  block.parameters = Parameters();
  WriteWeightsFile(path, block);
}

}  // namespace posesynth

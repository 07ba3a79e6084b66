#include "posesynth/cnn/energy_network.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>

#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

CnnArchitecture TinyArchitecture(GlobalPool pool = GlobalPool::kMax) {
  CnnArchitecture a;
  a.global_pool = pool;
  a.input_channels = 6;
  a.input_size_px = 16;
  a.conv1 = 3;
  a.conv2 = 4;
  a.conv3 = 3;
  a.conv4 = 5;
  a.fc1 = 4;
  a.fc2 = 3;
  return a;
}

CnnInput RandomInput(const CnnArchitecture& a, int batch, Rng& rng) {
  CnnInput input(batch, a.input_channels, a.input_size_px);
  for (float& v : input.values) v = static_cast<float>(rng.Uniform(-1, 1));
  return input;
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
}

// A plain-loop evaluation of the architecture of Krull et al. 2015, Sec. 3.3,
// from the documented Parameters() order, for checking the torch one.
class ReferenceNetwork {
 public:
  ReferenceNetwork(const CnnArchitecture& a, const std::vector<float>& p)
      : a_(a), p_(p) {}

  double Energy(const CnnInput& input, int k) {
    offset_ = 0;
    const int s = a_.input_size_px;
    Map x(a_.input_channels, std::vector<double>(s * s));
    for (int c = 0; c < a_.input_channels; ++c)
      for (int i = 0; i < s * s; ++i) x[c][i] = input.Image(k)[c * s * s + i];
    int side = s;
    x = Conv(x, side, a_.conv1);
    x = Conv(x, side, a_.conv2);
    // 2x2 max-pool, stride 2.
    const int pooled = side / 2;
    Map y(x.size(), std::vector<double>(pooled * pooled));
    for (size_t c = 0; c < x.size(); ++c)
      for (int r = 0; r < pooled; ++r)
        for (int q = 0; q < pooled; ++q)
          y[c][r * pooled + q] =
              std::max(std::max(x[c][2 * r * side + 2 * q],
                                x[c][2 * r * side + 2 * q + 1]),
                       std::max(x[c][(2 * r + 1) * side + 2 * q],
                                x[c][(2 * r + 1) * side + 2 * q + 1]));
    side = pooled;
    y = Conv(y, side, a_.conv3);
    y = Conv(y, side, a_.conv4);
    std::vector<double> h;
    for (const auto& channel : y) {
      h.push_back(a_.global_pool == GlobalPool::kMax
                      ? *std::max_element(channel.begin(), channel.end())
                      : std::accumulate(channel.begin(), channel.end(), 0.0) /
                            channel.size());
    }
    h = Dense(h, a_.fc1, true);
    h = Dense(h, a_.fc2, true);
    return Dense(h, 1, false)[0];
  }

 private:
  using Map = std::vector<std::vector<double>>;

  Map Conv(const Map& x, int& side, int out) {
    const int in = static_cast<int>(x.size());
    const int n = side - 2;
    const float* w = p_.data() + offset_;
    const float* b = w + out * in * 9;
    offset_ += out * in * 9 + out;
    Map y(out, std::vector<double>(n * n));
    for (int o = 0; o < out; ++o)
      for (int r = 0; r < n; ++r)
        for (int q = 0; q < n; ++q) {
          double sum = b[o];
          for (int c = 0; c < in; ++c)
            for (int dr = 0; dr < 3; ++dr)
              for (int dq = 0; dq < 3; ++dq)
                sum += w[((o * in + c) * 3 + dr) * 3 + dq] *
                       x[c][(r + dr) * side + q + dq];
          y[o][r * n + q] = std::tanh(sum);
        }
    side = n;
    return y;
  }

  std::vector<double> Dense(const std::vector<double>& x, int out, bool act) {
    const int in = static_cast<int>(x.size());
    const float* w = p_.data() + offset_;
    const float* b = w + out * in;
    offset_ += out * in + out;
    std::vector<double> y(out);
    for (int o = 0; o < out; ++o) {
      double sum = b[o];
      for (int i = 0; i < in; ++i) sum += w[o * in + i] * x[i];
      y[o] = act ? std::tanh(sum) : sum;
    }
    return y;
  }

  CnnArchitecture a_;
  std::vector<float> p_;
  size_t offset_ = 0;
};

class EnergyNetworkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ConfigureAllocatorForTorch(2); }
};

TEST_F(EnergyNetworkTest, ParameterCountMatchesArchitectureFormula) {
  Rng rng(1);
  const CnnArchitecture paper;
  EXPECT_EQ(EnergyNetwork(paper, rng).num_parameters(), 729217);
  EXPECT_EQ(EnergyNetwork(TinyArchitecture(), rng).num_parameters(),
            TinyArchitecture().NumParameters());
}

void ExpectForwardMatchesReference(const CnnArchitecture& a) {
  Rng rng(2);
  EnergyNetwork network(a, rng);
  // Bigger weights so that the tanh and max non-linearities matter.
  std::vector<float> p = network.Parameters();
  for (float& v : p) v *= 3.0f;
  network.SetParameters(p);
  const CnnInput input = RandomInput(a, 3, rng);
  const std::vector<double> energies = network.Forward(input);
  ASSERT_EQ(energies.size(), 3u);
  ReferenceNetwork reference(a, p);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(energies[k], reference.Energy(input, k), 1e-4) << k;
  }
  EXPECT_NE(energies[0], energies[1]);
}

TEST_F(EnergyNetworkTest, ForwardMatchesPlainLoopReferenceOfThePaperLayers) {
  for (GlobalPool pool : {GlobalPool::kMax, GlobalPool::kMean}) {
    SCOPED_TRACE(GlobalPoolName(pool));
    ExpectForwardMatchesReference(TinyArchitecture(pool));
  }
}

// The mean and the max of C4's maps are different features: the same
// weights give other energies.
TEST_F(EnergyNetworkTest, MeanAndMaxPoolGiveDifferentEnergies) {
  Rng rng(24);
  EnergyNetwork max_pool(TinyArchitecture(GlobalPool::kMax), rng);
  EnergyNetwork mean_pool(TinyArchitecture(GlobalPool::kMean), rng);
  mean_pool.SetParameters(max_pool.Parameters());
  const CnnInput input = RandomInput(TinyArchitecture(), 2, rng);
  const std::vector<double> e_max = max_pool.Forward(input);
  const std::vector<double> e_mean = mean_pool.Forward(input);
  for (int k = 0; k < 2; ++k) EXPECT_GT(std::abs(e_max[k] - e_mean[k]), 1e-4);
}

TEST_F(EnergyNetworkTest, BatchedEqualsSingleEvaluationAndSplitting) {
  Rng rng(3);
  CnnArchitecture a = TinyArchitecture();
  a.input_size_px = 20;
  EnergyNetwork network(a, rng, /*max_batch=*/2);
  const CnnInput input = RandomInput(a, 5, rng);
  const std::vector<double> batched = network.Forward(input);
  for (int k = 0; k < 5; ++k) {
    CnnInput single(1, a.input_channels, a.input_size_px);
    std::copy(input.Image(k), input.Image(k) + input.ImageSize(),
              single.values.begin());
    EXPECT_NEAR(network.Forward(single)[0], batched[k],
                1e-6 * (1 + std::abs(batched[k])));
  }
}

TEST_F(EnergyNetworkTest, RefusesInputOfWrongShape) {
  Rng rng(4);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  EXPECT_THROW(network.Forward(CnnInput(1, 5, a.input_size_px)), Error);
  EXPECT_THROW(network.Forward(CnnInput(1, 6, a.input_size_px + 1)), Error);
  CnnInput input(2, 6, a.input_size_px);
  EXPECT_THROW(network.AccumulateGradient(input, {1.0}), Error);
  EXPECT_THROW(network.SetParameters(std::vector<float>(3)), Error);
}

double WeightedEnergy(const EnergyNetwork& network, const CnnInput& input,
                      const std::vector<double>& weights) {
  const std::vector<double> e = network.Forward(input);
  double sum = 0.0;
  for (size_t k = 0; k < e.size(); ++k) sum += weights[k] * e[k];
  return sum;
}

void ExpectGradientEqualsFiniteDifferences(const CnnArchitecture& a) {
  Rng rng(5);
  EnergyNetwork network(a, rng, /*max_batch=*/2);
  std::vector<float> p = network.Parameters();
  for (float& v : p) v *= 2.0f;
  network.SetParameters(p);
  const CnnInput input = RandomInput(a, 3, rng);
  // The maximum-likelihood weights: +1 for the ground truth, -1/N per sample.
  const std::vector<double> weights = {1.0, -0.5, -0.5};
  network.ZeroGradient();
  network.AccumulateGradient(input, weights);
  const std::vector<float> gradient = network.Gradient();
  ASSERT_EQ(static_cast<int64_t>(gradient.size()), a.NumParameters());
  // Central differences in float32 with h = 1e-3: rounding ~1e-7 |E| / h is
  // about 1e-4, truncation O(h^2) is smaller, and h is small enough that no
  // max-pool's arg-max switches (at h = 1e-2 some do, and the difference
  // quotient then straddles a kink of the max).
  const double h = 1e-3;
  int checked = 0;
  for (size_t i = 0; i < p.size(); i += 7) {
    std::vector<float> plus = p, minus = p;
    plus[i] += h;
    minus[i] -= h;
    network.SetParameters(plus);
    const double e_plus = WeightedEnergy(network, input, weights);
    network.SetParameters(minus);
    const double e_minus = WeightedEnergy(network, input, weights);
    const double numeric = (e_plus - e_minus) / (2 * h);
    EXPECT_NEAR(gradient[i], numeric, 2e-3 + 1e-2 * std::abs(numeric)) << i;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST_F(EnergyNetworkTest, GradientOfWeightedBatchEqualsFiniteDifferences) {
  for (GlobalPool pool : {GlobalPool::kMax, GlobalPool::kMean}) {
    SCOPED_TRACE(GlobalPoolName(pool));
    ExpectGradientEqualsFiniteDifferences(TinyArchitecture(pool));
  }
}

TEST_F(EnergyNetworkTest, GradientAccumulatesAndSgdStepDescends) {
  Rng rng(6);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  const CnnInput input = RandomInput(a, 2, rng);
  network.AccumulateGradient(input, {1.0, 0.0});
  const std::vector<float> once = network.Gradient();
  network.AccumulateGradient(input, {1.0, 0.0});
  const std::vector<float> twice = network.Gradient();
  for (size_t i = 0; i < once.size(); ++i) {
    EXPECT_NEAR(twice[i], 2 * once[i], 1e-6 + 1e-5 * std::abs(once[i]));
  }
  network.ZeroGradient();
  const std::vector<float> zero = network.Gradient();
  EXPECT_TRUE(
      std::all_of(zero.begin(), zero.end(), [](float v) { return v == 0.0f; }));

  const std::vector<float> before = network.Parameters();
  network.AccumulateGradient(input, {1.0, 0.0});
  const std::vector<float> gradient = network.Gradient();
  const double rate = 0.05;
  network.SgdStep(rate);
  const std::vector<float> after = network.Parameters();
  for (size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(after[i], before[i] - rate * gradient[i], 1e-6);
  }
  // A small step against the gradient of E lowers E.
  CnnInput first(1, a.input_channels, a.input_size_px);
  std::copy(input.Image(0), input.Image(0) + input.ImageSize(),
            first.values.begin());
  network.SetParameters(before);
  const double e_before = network.Forward(first)[0];
  network.SetParameters(after);
  EXPECT_LT(network.Forward(first)[0], e_before);
}

TEST_F(EnergyNetworkTest, LayerNormalizedStepMovesEveryLayerByItsShare) {
  Rng rng(16);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  network.ScaleOutputLayer(1000.0);
  const CnnInput input = RandomInput(a, 2, rng);
  network.AccumulateGradient(input, {1.0, -1.0});
  const std::vector<float> gradient = network.Gradient();
  const std::vector<double> gradient_norms = network.GradientNorms();
  const std::vector<float> before = network.Parameters();
  const double rate = 0.01;
  const std::vector<double> steps = network.LayerNormalizedStep(rate);
  const std::vector<float> after = network.Parameters();
  ASSERT_EQ(steps.size(), 7u);
  // Per layer (weight and bias, Parameters() order): the step is
  // -rate |theta_l| / |g_l| g_l, whose norm is rate |theta_l|.
  const int64_t sizes[7] = {(9 * 6 + 1) * 3, (9 * 3 + 1) * 4, (9 * 4 + 1) * 3,
                            (9 * 3 + 1) * 5, (5 + 1) * 4,     (4 + 1) * 3,
                            (3 + 1) * 1};
  size_t offset = 0;
  for (int layer = 0; layer < 7; ++layer) {
    double norm = 0.0, gradient_norm = 0.0, moved = 0.0;
    for (int64_t i = 0; i < sizes[layer]; ++i, ++offset) {
      norm += double(before[offset]) * before[offset];
      gradient_norm += double(gradient[offset]) * gradient[offset];
    }
    norm = std::sqrt(norm);
    gradient_norm = std::sqrt(gradient_norm);
    EXPECT_NEAR(gradient_norms[layer], gradient_norm, 1e-4 * gradient_norm);
    const double factor = rate * norm / gradient_norm;
    for (int64_t i = offset - sizes[layer]; i < static_cast<int64_t>(offset);
         ++i) {
      EXPECT_NEAR(after[i], before[i] - factor * gradient[i],
                  1e-6 + 1e-5 * std::abs(before[i]));
      moved += double(after[i] - before[i]) * (after[i] - before[i]);
    }
    EXPECT_NEAR(std::sqrt(moved), rate * norm, 1e-3 * rate * norm) << layer;
    EXPECT_NEAR(steps[layer], rate * norm, 1e-4 * rate * norm) << layer;
  }
  EXPECT_EQ(offset, before.size());
  // And the plain step reports rate |g_l|.
  network.SetParameters(before);
  const std::vector<double> sgd = network.SgdStep(1e-3);
  for (int layer = 0; layer < 7; ++layer) {
    EXPECT_NEAR(sgd[layer], 1e-3 * gradient_norms[layer],
                1e-6 * gradient_norms[layer]);
  }
}

TEST_F(EnergyNetworkTest, SaturatedShareCountsTanhUnitsNearOne) {
  Rng rng(17);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  const CnnInput input = RandomInput(a, 3, rng);
  // Zero weights and biases: every tanh is 0.
  const std::vector<float> zero(network.num_parameters(), 0.0f);
  network.SetParameters(zero);
  std::vector<double> share = network.SaturatedShare(input);
  ASSERT_EQ(share.size(), 6u);
  for (double s : share) EXPECT_EQ(s, 0.0);
  // Biases of 10 and zero weights: every tanh is tanh(10) > 0.99.
  std::vector<float> biased = zero;
  size_t offset = 0;
  const int64_t weights[7] = {9 * 6 * 3, 9 * 3 * 4, 9 * 4 * 3, 9 * 3 * 5,
                              5 * 4,     4 * 3,     3};
  const int64_t outs[7] = {3, 4, 3, 5, 4, 3, 1};
  for (int layer = 0; layer < 7; ++layer) {
    offset += weights[layer];
    for (int64_t i = 0; i < outs[layer]; ++i) biased[offset++] = 10.0f;
  }
  network.SetParameters(biased);
  share = network.SaturatedShare(input);
  for (double s : share) EXPECT_EQ(s, 1.0);
  // Biases of 0.5: every tanh is 0.462, saturated only below that.
  for (float& v : biased) v = v == 10.0f ? 0.5f : 0.0f;
  network.SetParameters(biased);
  for (double s : network.SaturatedShare(input)) EXPECT_EQ(s, 0.0);
  for (double s : network.SaturatedShare(input, 0.4)) EXPECT_EQ(s, 1.0);
}

TEST_F(EnergyNetworkTest, GradientPassReportsTheSaturationOfItsForward) {
  Rng rng(19);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  std::vector<float> p = network.Parameters();
  for (float& v : p) v *= 8.0f;  // some units saturate, some not
  network.SetParameters(p);
  const CnnInput input = RandomInput(a, 3, rng);
  std::vector<double> share;
  network.AccumulateGradient(input, {1.0, -0.5, -0.5}, &share);
  EXPECT_EQ(share, network.SaturatedShare(input));
  EXPECT_TRUE(std::any_of(share.begin(), share.end(),
                          [](double s) { return s > 0.0 && s < 1.0; }));
}

// Forward pools C2 (and C4's max) before their tanh; the gradient pass that
// reports the saturation keeps the whole tanh maps and pools after: the same
// energies.
void ExpectForwardEqualsGradientPass(const CnnArchitecture& a) {
  Rng rng(23);
  EnergyNetwork network(a, rng);
  std::vector<float> p = network.Parameters();
  for (float& v : p) v *= 3.0f;  // so that the maxima and the tanh matter
  network.SetParameters(p);
  const CnnInput input = RandomInput(a, 4, rng);
  const std::vector<double> pooled_first = network.Forward(input);
  std::vector<double> share;
  const std::vector<double> pooled_after =
      network.AccumulateGradient(input, {1.0, 0.0, 0.0, 0.0}, &share);
  ASSERT_EQ(pooled_after.size(), pooled_first.size());
  for (size_t k = 0; k < pooled_first.size(); ++k) {
    EXPECT_NEAR(pooled_first[k], pooled_after[k],
                1e-6 * (1 + std::abs(pooled_after[k])))
        << k;
  }
  EXPECT_NE(pooled_first[0], pooled_first[1]);
}

TEST_F(EnergyNetworkTest, PoolingBeforeTanhGivesTheEnergiesOfPoolingAfter) {
  for (GlobalPool pool : {GlobalPool::kMax, GlobalPool::kMean}) {
    SCOPED_TRACE(GlobalPoolName(pool));
    ExpectForwardEqualsGradientPass(TinyArchitecture(pool));
  }
}

TEST_F(EnergyNetworkTest, ScaleOutputLayerScalesTheEnergy) {
  Rng rng(7);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  const CnnInput input = RandomInput(a, 2, rng);
  const std::vector<double> e = network.Forward(input);
  network.ScaleOutputLayer(1000.0);
  const std::vector<double> scaled = network.Forward(input);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(scaled[k], 1000.0 * e[k], 1e-3 * (1 + std::abs(e[k])));
  }
}

TEST_F(EnergyNetworkTest, SaveLoadRoundTripGivesBitIdenticalOutputs) {
  Rng rng(8);
  const CnnArchitecture a = TinyArchitecture(GlobalPool::kMean);
  EnergyNetwork network(a, rng);
  network.SetHeader("--gamma0=10 --lambda=0.5", 1234);
  network.SetInputEncoding(CnnInputEncoding{1.5});
  const std::string path = TempPath("weights.pscnn");
  network.Save(path);
  const EnergyNetwork loaded = EnergyNetwork::Load(path);
  EXPECT_EQ(loaded.architecture(), a);
  EXPECT_EQ(loaded.architecture().global_pool, GlobalPool::kMean);
  EXPECT_EQ(loaded.header().training_config, "--gamma0=10 --lambda=0.5");
  EXPECT_EQ(loaded.header().seed, 1234u);
  EXPECT_EQ(loaded.header().input_encoding.depth_clip_diameters, 1.5);
  EXPECT_EQ(loaded.Parameters(), network.Parameters());
  const CnnInput input = RandomInput(a, 4, rng);
  EXPECT_EQ(loaded.Forward(input), network.Forward(input));
  std::remove(path.c_str());
}

std::vector<char> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), bytes.size());
}

void ExpectLoadFailsNamingFile(const std::string& path,
                               const std::string& problem) {
  try {
    EnergyNetwork::Load(path);
    ADD_FAILURE() << "loaded a bad file: " << problem;
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
  }
}

// Saves `network`, then rewrites the file as format `version` by removing
// the header bytes [first_removed, 68) that later versions added (the
// encoding's double at 44, the Brachmann weight's at 52, the global pool's
// uint32 at 60, the supersampling's uint32 at 64; the eight architecture
// fields end at 12 + 32), and loads it.
EnergyNetwork LoadAsOlderVersion(const EnergyNetwork& network,
                                 const std::string& path, char version,
                                 int first_removed) {
  network.Save(path);
  std::vector<char> bytes = ReadBytes(path);
  bytes.erase(bytes.begin() + first_removed, bytes.begin() + 68);
  bytes[8] = version;
  WriteBytes(path, bytes);
  EnergyNetwork loaded = EnergyNetwork::Load(path);
  std::remove(path.c_str());
  return loaded;
}

TEST_F(EnergyNetworkTest, VersionOneFilesLoadWithMillimetreDepth) {
  Rng rng(18);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  network.SetInputEncoding(CnnInputEncoding{1.0});
  const EnergyNetwork loaded =
      LoadAsOlderVersion(network, TempPath("v1.pscnn"), 1, 44);
  EXPECT_TRUE(loaded.header().input_encoding.depth_in_millimetres());
  EXPECT_EQ(loaded.Parameters(), network.Parameters());
}

TEST_F(EnergyNetworkTest, VersionTwoFilesLoadAsThePapersEnergy) {
  Rng rng(19);
  EnergyNetwork network(TinyArchitecture(), rng);
  network.SetInputEncoding(CnnInputEncoding{1.0});
  network.SetBrachmannWeight(40.0);
  const std::string path = TempPath("v4_alpha.pscnn");
  network.Save(path);
  EXPECT_EQ(EnergyNetwork::Load(path).header().brachmann_weight, 40.0);
  const EnergyNetwork loaded =
      LoadAsOlderVersion(network, TempPath("v2.pscnn"), 2, 52);
  EXPECT_EQ(loaded.header().brachmann_weight, 0.0);
  EXPECT_EQ(loaded.header().input_encoding.depth_clip_diameters, 1.0);
  EXPECT_EQ(loaded.Parameters(), network.Parameters());
  std::remove(path.c_str());
  EXPECT_THROW(network.SetBrachmannWeight(-1.0), Error);
  EXPECT_THROW(
      network.SetBrachmannWeight(std::numeric_limits<double>::infinity()),
      Error);
}

TEST_F(EnergyNetworkTest, VersionThreeFilesLoadWithThePapersMaxPool) {
  Rng rng(25);
  const CnnArchitecture a = TinyArchitecture(GlobalPool::kMean);
  EnergyNetwork network(a, rng);
  network.SetBrachmannWeight(30.0);
  const EnergyNetwork loaded =
      LoadAsOlderVersion(network, TempPath("v3.pscnn"), 3, 60);
  EXPECT_EQ(loaded.architecture().global_pool, GlobalPool::kMax);
  EXPECT_EQ(loaded.header().brachmann_weight, 30.0);
  EXPECT_EQ(loaded.Parameters(), network.Parameters());
}

TEST_F(EnergyNetworkTest, SupersamplingRoundTripsAndVersionFourHasNone) {
  Rng rng(26);
  EnergyNetwork network(TinyArchitecture(), rng);
  CnnInputEncoding encoding;
  encoding.depth_clip_diameters = 1.0;
  encoding.supersampling = 3;
  network.SetInputEncoding(encoding);
  const std::string path = TempPath("v5.pscnn");
  network.Save(path);
  EXPECT_EQ(EnergyNetwork::Load(path).header().input_encoding, encoding);
  std::remove(path.c_str());
  const EnergyNetwork loaded =
      LoadAsOlderVersion(network, TempPath("v4.pscnn"), 4, 64);
  EXPECT_EQ(loaded.header().input_encoding.supersampling, 1);
  EXPECT_EQ(loaded.header().input_encoding.depth_clip_diameters, 1.0);
  EXPECT_EQ(loaded.Parameters(), network.Parameters());
  encoding.supersampling = 0;
  EXPECT_THROW(network.SetInputEncoding(encoding), Error);
  encoding.supersampling = CnnInputEncoding::kMaxSupersampling + 1;
  EXPECT_THROW(network.SetInputEncoding(encoding), Error);
}

TEST_F(EnergyNetworkTest, BadWeightFilesAreRefused) {
  Rng rng(9);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  const std::string good = TempPath("good.pscnn");
  const std::string bad = TempPath("bad.pscnn");
  network.Save(good);
  const std::vector<char> bytes = ReadBytes(good);

  ExpectLoadFailsNamingFile(TempPath("missing.pscnn"), "cannot open");

  std::vector<char> wrong_magic = bytes;
  wrong_magic[0] = 'X';
  WriteBytes(bad, wrong_magic);
  ExpectLoadFailsNamingFile(bad, "bad magic");

  std::vector<char> wrong_version = bytes;
  wrong_version[8] = 7;
  WriteBytes(bad, wrong_version);
  ExpectLoadFailsNamingFile(bad, "version 7");

  std::vector<char> wrong_width = bytes;
  wrong_width[12 + 4 * 2] = 0;  // conv1 = 0
  WriteBytes(bad, wrong_width);
  ExpectLoadFailsNamingFile(bad, "positive");

  std::vector<char> negative_clip = bytes;
  const double clip = -1.0;
  std::memcpy(negative_clip.data() + 44, &clip, sizeof(clip));
  WriteBytes(bad, negative_clip);
  ExpectLoadFailsNamingFile(bad, "depth_clip_diameters");

  std::vector<char> negative_alpha = bytes;
  const double alpha = -2.0;
  std::memcpy(negative_alpha.data() + 52, &alpha, sizeof(alpha));
  WriteBytes(bad, negative_alpha);
  ExpectLoadFailsNamingFile(bad, "brachmann_weight");

  std::vector<char> unknown_pool = bytes;
  const uint32_t pool = 2;
  std::memcpy(unknown_pool.data() + 60, &pool, sizeof(pool));
  WriteBytes(bad, unknown_pool);
  ExpectLoadFailsNamingFile(bad, "global pool 2 is neither 0 (max) nor 1");

  // Truncated inside the header, inside the parameters and before the end.
  for (size_t keep : {size_t{20}, bytes.size() / 2, bytes.size() - 2}) {
    WriteBytes(bad, std::vector<char>(bytes.begin(), bytes.begin() + keep));
    ExpectLoadFailsNamingFile(bad, "truncated");
  }

  std::vector<char> trailing = bytes;
  trailing.push_back('!');
  WriteBytes(bad, trailing);
  ExpectLoadFailsNamingFile(bad, "trailing");
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

// A network torch cannot allocate (C3 alone, 3 x 3 x 65536 x 65536 floats,
// would take 155 GB; 65536 is the widest layer an architecture may have)
// fails with the posesynth::Error that callers catch, naming the network and
// torch's reason, not with torch's own exception type.
TEST_F(EnergyNetworkTest, Float32IsTheDefaultPrecision) {
  Rng rng(11);
  EXPECT_EQ(EnergyNetwork(TinyArchitecture(), rng).forward_precision(),
            CnnPrecision::kFloat32);
}

// Called where the CPU has AVX512-BF16.
void ExpectMeanPoolBFloat16NearReference() {
  Rng rng(26);
  const CnnArchitecture a = TinyArchitecture(GlobalPool::kMean);
  EnergyNetwork network(a, rng);
  std::vector<float> p = network.Parameters();
  for (float& v : p) v *= 3.0f;
  network.SetParameters(p);
  network.SetForwardPrecision(CnnPrecision::kBFloat16);
  const CnnInput input = RandomInput(a, 4, rng);
  const std::vector<double> energies = network.Forward(input);
  ReferenceNetwork reference(a, p);
  for (int k = 0; k < input.batch; ++k) {
    const double e = reference.Energy(input, k);
    EXPECT_NEAR(energies[k], e, 0.02 * (0.1 + std::abs(e)))
        << "mean pool " << k;
  }
}

// Where the CPU has AVX512-BF16: Forward in bfloat16 stays near the
// plain-loop reference, follows every change of the weights, and float32
// comes back bit for bit. Elsewhere the option is refused.
TEST_F(EnergyNetworkTest, BFloat16ForwardFollowsTheWeightsOrIsRefused) {
  Rng rng(12);
  const CnnArchitecture a = TinyArchitecture();
  EnergyNetwork network(a, rng);
  const CnnInput input = RandomInput(a, 4, rng);
  const std::vector<double> float32 = network.Forward(input);
  if (!EnergyNetwork::BFloat16Supported()) {
    EXPECT_THROW(network.SetForwardPrecision(CnnPrecision::kBFloat16), Error);
    EXPECT_EQ(network.forward_precision(), CnnPrecision::kFloat32);
    EXPECT_EQ(network.Forward(input), float32);
    return;
  }
  network.SetForwardPrecision(CnnPrecision::kBFloat16);
  EXPECT_EQ(network.forward_precision(), CnnPrecision::kBFloat16);
  auto expect_near_reference = [&](const char* when) {
    const std::vector<double> energies = network.Forward(input);
    ReferenceNetwork reference(a, network.Parameters());
    for (int k = 0; k < input.batch; ++k) {
      const double e = reference.Energy(input, k);
      EXPECT_NEAR(energies[k], e, 0.02 * (0.1 + std::abs(e))) << when << k;
    }
    return energies;
  };
  const std::vector<double> initial = expect_near_reference("initial ");
  EXPECT_NE(initial, float32);  // rounded to bfloat16 indeed
  network.ScaleOutputLayer(3.0);
  expect_near_reference("scaled output ");
  std::vector<float> p = network.Parameters();
  for (float& v : p) v *= -2.0f;
  network.SetParameters(p);
  expect_near_reference("new parameters ");
  std::vector<double> weights(input.batch, 1.0);
  network.ZeroGradient();
  network.AccumulateGradient(input, weights);
  network.SgdStep(0.5);
  expect_near_reference("after SgdStep ");
  network.LayerNormalizedStep(0.1);
  expect_near_reference("after LayerNormalizedStep ");
  const std::vector<double> changed = network.Forward(input);
  network.SetForwardPrecision(CnnPrecision::kFloat32);
  EnergyNetwork same(a, rng);
  same.SetParameters(network.Parameters());
  EXPECT_EQ(network.Forward(input), same.Forward(input));
  EXPECT_NE(network.Forward(input), changed);
  ExpectMeanPoolBFloat16NearReference();
}

TEST_F(EnergyNetworkTest, TorchErrorsLeaveAsPosesynthErrors) {
  CnnArchitecture huge = TinyArchitecture();
  huge.conv1 = 1;
  huge.conv2 = 65536;
  huge.conv3 = 65536;
  Rng rng(10);
  try {
    EnergyNetwork network(huge, rng);
    FAIL() << "a network of " << huge.NumParameters()
           << " parameters was allocated";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("EnergyNetwork: ", 0), 0u) << message;
    EXPECT_NE(message.find("allocate"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace posesynth

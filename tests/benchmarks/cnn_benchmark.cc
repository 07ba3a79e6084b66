// The energy network of Krull et al. 2015 (Sec. 3.3) at the paper's size
// (100x100x6 input, 729k parameters, 4.6 GFLOP per forward pass) on the
// CPU: forward passes at batch 1 and 32, and the backward pass of one
// maximum-likelihood step (the ground truth and 100 samples). Counters:
// poses/s and GFLOP/s (forward FLOP; backward counted as twice forward).
#include <benchmark/benchmark.h>

#include "posesynth/cnn/energy_network.h"
#include "posesynth/cnn/torch_runtime.h"

namespace posesynth {
namespace {

CnnInput RandomInput(int batch, Rng& rng) {
  CnnInput input(batch, 6, 100);
  for (float& v : input.values) v = static_cast<float>(rng.Uniform(-1, 1));
  return input;
}

void BM_CnnForward(benchmark::State& state) {
  ConfigureAllocatorForTorch(2);
  Rng rng(1);
  const EnergyNetwork network(CnnArchitecture(), rng);
  const int batch = static_cast<int>(state.range(0));
  const CnnInput input = RandomInput(batch, rng);
  for (auto _ : state) benchmark::DoNotOptimize(network.Forward(input));
  const double poses = static_cast<double>(state.iterations()) * batch;
  state.counters["poses/s"] =
      benchmark::Counter(poses, benchmark::Counter::kIsRate);
  state.counters["GFLOP/s"] =
      benchmark::Counter(poses * CnnArchitecture().ForwardFlop() / 1e9,
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CnnForward)->Arg(1)->Arg(32)->Unit(benchmark::kMillisecond);

void BM_CnnLikelihoodGradient(benchmark::State& state) {
  ConfigureAllocatorForTorch(2);
  Rng rng(2);
  EnergyNetwork network(CnnArchitecture(), rng);
  const int batch = static_cast<int>(state.range(0));
  const CnnInput input = RandomInput(batch, rng);
  std::vector<double> weights(batch, -1.0 / (batch - 1));
  weights[0] = 1.0;
  for (auto _ : state) {
    network.ZeroGradient();
    benchmark::DoNotOptimize(network.AccumulateGradient(input, weights));
    network.SgdStep(1e-6);
  }
  const double poses = static_cast<double>(state.iterations()) * batch;
  state.counters["GFLOP/s"] =
      benchmark::Counter(3 * poses * CnnArchitecture().ForwardFlop() / 1e9,
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CnnLikelihoodGradient)->Arg(101)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace posesynth

// The energy network of Krull et al. 2015 (Sec. 3.3) at the paper's size
// (100x100x6 input, 729k parameters, 4.6 GFLOP per forward pass) on the
// CPU, against this machine's arithmetic peak measured in the same run
// (machine_peak.h):
//   BM_MachinePeak          the fp32 FMA peak of all cores, and the bf16
//                           dot-product peak where the CPU has AVX512-BF16;
//   BM_CnnForward           forward passes at batch 1 and 32, on 1 and 2
//                           torch threads, float32 and (where supported)
//                           bfloat16 convolutions;
//   BM_CnnLikelihoodGradient the backward pass of one maximum-likelihood
//                           step (the ground truth and 100 samples);
//   BM_Tanh                 tanh of as many floats as C1's output at batch
//                           32 (39.3M), on one thread: std::tanh float by
//                           float against TanhInPlace's kernels
//                           (cnn/vector_tanh.h), in ns per float.
// Counters: ms/pose, GFLOP/s (forward FLOP; backward counted as twice
// forward), peak GFLOP/s (the peak of the precision used, all cores,
// measured right after the timed loop) and %peak. Times are wall-clock
// (UseRealTime): torch's threads do the work.
//
//   build/cnn_benchmark --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "machine_peak.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/cnn/vector_tanh.h"

namespace posesynth {
namespace {

using benchmarks::MachinePeak;
using benchmarks::PeakKernel;

int MachineThreads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

CnnInput RandomInput(int batch, Rng& rng) {
  CnnInput input(batch, 6, 100);
  for (float& v : input.values) v = static_cast<float>(rng.Uniform(-1, 1));
  return input;
}

// Sets the counters of a run that did `flop` per iteration in `seconds`
// (wall clock), against the peak of `kernel` measured now.
void ReportShareOfPeak(benchmark::State& state, double flop, double poses,
                       double seconds, PeakKernel kernel) {
  const double iterations = static_cast<double>(state.iterations());
  const double gflops = flop * iterations / seconds / 1e9;
  const double peak =
      benchmarks::PeakGflops(kernel, MachineThreads(), /*trials=*/3);
  state.counters["ms/pose"] = 1e3 * seconds / (iterations * poses);
  state.counters["GFLOP/s"] = gflops;
  state.counters["peak GFLOP/s"] = peak;
  state.counters["%peak"] = peak > 0.0 ? 100.0 * gflops / peak : 0.0;
  state.SetLabel(benchmarks::PeakKernelName(kernel));
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// Arg 0: fp32 FMA; 1: bf16 dot products.
void BM_MachinePeak(benchmark::State& state) {
  const PeakKernel kernel = state.range(0) == 0 ? benchmarks::Fp32PeakKernel()
                                                : PeakKernel::kAvx512Bf16;
  double best = 0.0;
  for (auto _ : state) {
    best = std::max(
        best, benchmarks::MeasureGflops(kernel, MachineThreads(), 1 << 24));
  }
  state.counters["GFLOP/s"] = best;
  state.counters["threads"] = MachineThreads();
  state.SetLabel(benchmarks::PeakKernelName(kernel));
}

void PeakArgs(benchmark::internal::Benchmark* b) {
  b->ArgName("bf16")->Arg(0);
  if (benchmarks::CpuHasAvx512Bf16()) b->Arg(1);
}
BENCHMARK(BM_MachinePeak)->Apply(PeakArgs)->UseRealTime();

// Args: batch, torch threads, bf16 (0: float32; 1: CnnPrecision::kBFloat16).
void BM_CnnForward(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  ConfigureAllocatorForTorch(static_cast<int>(state.range(1)));
  const bool bf16 = state.range(2) != 0;
  Rng rng(1);
  EnergyNetwork network(CnnArchitecture(), rng);
  if (bf16) network.SetForwardPrecision(CnnPrecision::kBFloat16);
  const CnnInput input = RandomInput(batch, rng);
  benchmark::DoNotOptimize(network.Forward(input));  // warm-up
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(network.Forward(input));
  ReportShareOfPeak(
      state, batch * CnnArchitecture().ForwardFlop(), batch, Seconds(start),
      bf16 ? PeakKernel::kAvx512Bf16 : benchmarks::Fp32PeakKernel());
  ConfigureAllocatorForTorch(MachineThreads());
}

void ForwardArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"batch", "threads", "bf16"});
  const bool bf16 = EnergyNetwork::BFloat16Supported();
  for (int batch : {1, 32}) {
    for (int threads : {1, 2}) {
      b->Args({batch, threads, 0});
      if (bf16) b->Args({batch, threads, 1});
    }
  }
}
BENCHMARK(BM_CnnForward)
    ->Apply(ForwardArgs)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Args: batch, torch threads.
void BM_CnnLikelihoodGradient(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  ConfigureAllocatorForTorch(static_cast<int>(state.range(1)));
  Rng rng(2);
  EnergyNetwork network(CnnArchitecture(), rng);
  const CnnInput input = RandomInput(batch, rng);
  std::vector<double> weights(batch, -1.0 / (batch - 1));
  weights[0] = 1.0;
  network.ZeroGradient();
  benchmark::DoNotOptimize(network.AccumulateGradient(input, weights));
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    network.ZeroGradient();
    benchmark::DoNotOptimize(network.AccumulateGradient(input, weights));
    network.SgdStep(1e-6);
  }
  ReportShareOfPeak(state, 3.0 * batch * CnnArchitecture().ForwardFlop(), batch,
                    Seconds(start), benchmarks::Fp32PeakKernel());
  ConfigureAllocatorForTorch(MachineThreads());
}
BENCHMARK(BM_CnnLikelihoodGradient)
    ->ArgNames({"batch", "threads"})
    ->Args({101, 1})
    ->Args({101, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Arg: 0 std::tanh, 1 AVX-512, 2 AVX2, 3 SSE2 (skipped where the CPU lacks
// it).
void BM_Tanh(benchmark::State& state) {
  ConfigureAllocatorForTorch(1);
  const VectorIsa isas[] = {VectorIsa::kAvx512, VectorIsa::kAvx2,
                            VectorIsa::kSse2};
  const int kernel = static_cast<int>(state.range(0));
  if (kernel > 0 && !VectorIsaSupported(isas[kernel - 1])) {
    state.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  const int64_t count = int64_t{32} * 128 * 98 * 98;
  Rng rng(5);
  std::vector<float> source(static_cast<size_t>(count));
  for (float& v : source) v = static_cast<float>(rng.Uniform(-3, 3));
  std::vector<float> values = source;
  double kernel_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    values = source;
    state.ResumeTiming();
    const auto start = std::chrono::steady_clock::now();
    if (kernel == 0) {
      for (float& v : values) v = std::tanh(v);
    } else {
      TanhInPlace(values.data(), count, isas[kernel - 1]);
    }
    kernel_s += Seconds(start);
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["ns/float"] =
      1e9 * kernel_s /
      (static_cast<double>(count) * static_cast<double>(state.iterations()));
  const char* names[] = {"std::tanh", "avx512", "avx2", "sse2"};
  state.SetLabel(names[kernel]);
}
BENCHMARK(BM_Tanh)->ArgName("kernel")->DenseRange(0, 3)->UseRealTime()->Unit(
    benchmark::kMillisecond);

}  // namespace
}  // namespace posesynth

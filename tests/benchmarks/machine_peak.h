#pragma once

// The arithmetic peak of this machine, measured: every thread runs a
// register-blocked loop of independent multiply-adds (no loads, no
// dependencies within a round), so that the FMA pipes of all cores stay
// full. The instruction set is chosen at run time, never assumed:
//   fp32  AVX-512F vfmadd (16 lanes x 2 FLOP), else AVX2+FMA (8 lanes x 2);
//   bf16  AVX512-BF16 vdpbf16ps (16 lanes x 2 products x 2 FLOP), where
//         the CPU has it.
// The benchmarks print their speed as a share of the peak measured in the
// same run (the best of a few short trials, so that a shared machine's
// other work lowers it as little as it can).

#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace posesynth {
namespace benchmarks {

enum class PeakKernel { kNone, kAvx2Fp32, kAvx512Fp32, kAvx512Bf16 };

inline const char* PeakKernelName(PeakKernel kernel) {
  switch (kernel) {
    case PeakKernel::kAvx2Fp32:
      return "avx2 vfmadd231ps ymm";
    case PeakKernel::kAvx512Fp32:
      return "avx512f vfmadd231ps zmm";
    case PeakKernel::kAvx512Bf16:
      return "avx512_bf16 vdpbf16ps zmm";
    case PeakKernel::kNone:
      break;
  }
  return "none";
}

// The fp32 kernel this CPU runs: AVX-512F where present, else AVX2+FMA.
inline PeakKernel Fp32PeakKernel() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return PeakKernel::kAvx512Fp32;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    return PeakKernel::kAvx2Fp32;
  }
  return PeakKernel::kNone;
}

inline bool CpuHasAvx512Bf16() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") &&
         __builtin_cpu_supports("avx512bf16");
}

namespace internal {

// Each round: kAccumulators independent FMAs, acc = acc * a + b (a < 1, so
// the values converge and never overflow or turn denormal). Enough
// accumulators to cover latency x pipes on every core seen (4 x 2 on Zen 5,
// 5 x 2 on Zen 1).
// The sum of the 16 lanes (GCC 12's _mm512_reduce_add_ps warns with
// -Wuninitialized).
__attribute__((target("avx512f"))) inline float SumLanes(__m512 v) {
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, v);
  float total = 0.0f;
  for (float lane : lanes) total += lane;
  return total;
}

#define POSESYNTH_PEAK_REPEAT8(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7)

__attribute__((target("avx512f"))) inline float Avx512Fp32Rounds(
    int64_t rounds) {
  const __m512 a = _mm512_set1_ps(0.999f);
  const __m512 b = _mm512_set1_ps(1e-3f);
#define POSESYNTH_DECLARE(i)                      \
  __m512 x##i = _mm512_set1_ps(1.0f + 0.01f * i); \
  __m512 y##i = _mm512_set1_ps(2.0f + 0.01f * i); \
  __m512 z##i = _mm512_set1_ps(3.0f + 0.01f * i);
  POSESYNTH_PEAK_REPEAT8(POSESYNTH_DECLARE)
#undef POSESYNTH_DECLARE
  for (int64_t r = 0; r < rounds; ++r) {
#define POSESYNTH_STEP(i)             \
  x##i = _mm512_fmadd_ps(x##i, a, b); \
  y##i = _mm512_fmadd_ps(y##i, a, b); \
  z##i = _mm512_fmadd_ps(z##i, a, b);
    POSESYNTH_PEAK_REPEAT8(POSESYNTH_STEP)
#undef POSESYNTH_STEP
    // Keeps the 24 accumulators in registers, the loop not folded.
    asm volatile("" : "+v"(x0), "+v"(y0), "+v"(z0));
  }
  __m512 sum = _mm512_setzero_ps();
#define POSESYNTH_SUM(i) \
  sum = _mm512_add_ps(sum, _mm512_add_ps(x##i, _mm512_add_ps(y##i, z##i)));
  POSESYNTH_PEAK_REPEAT8(POSESYNTH_SUM)
#undef POSESYNTH_SUM
  return SumLanes(sum);
}
constexpr double kAvx512Fp32FlopPerRound = 24 * 16 * 2;

__attribute__((target("avx2,fma"))) inline float Avx2Fp32Rounds(
    int64_t rounds) {
  const __m256 a = _mm256_set1_ps(0.999f);
  const __m256 b = _mm256_set1_ps(1e-3f);
#define POSESYNTH_DECLARE(i)                      \
  __m256 x##i = _mm256_set1_ps(1.0f + 0.01f * i); \
  __m256 y##i = _mm256_set1_ps(2.0f + 0.01f * i);
  POSESYNTH_PEAK_REPEAT8(POSESYNTH_DECLARE)
#undef POSESYNTH_DECLARE
  for (int64_t r = 0; r < rounds; ++r) {
#define POSESYNTH_STEP(i)             \
  x##i = _mm256_fmadd_ps(x##i, a, b); \
  y##i = _mm256_fmadd_ps(y##i, a, b);
    POSESYNTH_PEAK_REPEAT8(POSESYNTH_STEP)
#undef POSESYNTH_STEP
    asm volatile("" : "+x"(x0), "+x"(y0));
  }
  __m256 sum = _mm256_setzero_ps();
#define POSESYNTH_SUM(i) sum = _mm256_add_ps(sum, _mm256_add_ps(x##i, y##i));
  POSESYNTH_PEAK_REPEAT8(POSESYNTH_SUM)
#undef POSESYNTH_SUM
  alignas(32) float lanes[8];
  _mm256_store_ps(lanes, sum);
  float total = 0.0f;
  for (float lane : lanes) total += lane;
  return total;
}
constexpr double kAvx2Fp32FlopPerRound = 16 * 8 * 2;

// vdpbf16ps: each of the 16 fp32 lanes adds two bf16 products.
__attribute__((target("avx512f,avx512bf16"))) inline float Avx512Bf16Rounds(
    int64_t rounds) {
  // 0x3f7f is bf16 0.99609375; pairs of it in every 32-bit lane.
  const __m512bh a = (__m512bh)_mm512_set1_epi32(0x3f7f3f7f);
  const __m512bh b = (__m512bh)_mm512_set1_epi32(0x3a833a83);  // ~1e-3
#define POSESYNTH_DECLARE(i)                      \
  __m512 x##i = _mm512_set1_ps(1.0f + 0.01f * i); \
  __m512 y##i = _mm512_set1_ps(2.0f + 0.01f * i); \
  __m512 z##i = _mm512_set1_ps(3.0f + 0.01f * i);
  POSESYNTH_PEAK_REPEAT8(POSESYNTH_DECLARE)
#undef POSESYNTH_DECLARE
  for (int64_t r = 0; r < rounds; ++r) {
#define POSESYNTH_STEP(i)              \
  x##i = _mm512_dpbf16_ps(x##i, a, b); \
  y##i = _mm512_dpbf16_ps(y##i, a, b); \
  z##i = _mm512_dpbf16_ps(z##i, a, b);
    POSESYNTH_PEAK_REPEAT8(POSESYNTH_STEP)
#undef POSESYNTH_STEP
    asm volatile("" : "+v"(x0), "+v"(y0), "+v"(z0));
  }
  __m512 sum = _mm512_setzero_ps();
#define POSESYNTH_SUM(i) \
  sum = _mm512_add_ps(sum, _mm512_add_ps(x##i, _mm512_add_ps(y##i, z##i)));
  POSESYNTH_PEAK_REPEAT8(POSESYNTH_SUM)
#undef POSESYNTH_SUM
  return SumLanes(sum);
}
constexpr double kAvx512Bf16FlopPerRound = 24 * 16 * 4;

#undef POSESYNTH_PEAK_REPEAT8

inline double FlopPerRound(PeakKernel kernel) {
  switch (kernel) {
    case PeakKernel::kAvx2Fp32:
      return kAvx2Fp32FlopPerRound;
    case PeakKernel::kAvx512Fp32:
      return kAvx512Fp32FlopPerRound;
    case PeakKernel::kAvx512Bf16:
      return kAvx512Bf16FlopPerRound;
    case PeakKernel::kNone:
      break;
  }
  return 0.0;
}

inline float RunRounds(PeakKernel kernel, int64_t rounds) {
  switch (kernel) {
    case PeakKernel::kAvx2Fp32:
      return Avx2Fp32Rounds(rounds);
    case PeakKernel::kAvx512Fp32:
      return Avx512Fp32Rounds(rounds);
    case PeakKernel::kAvx512Bf16:
      return Avx512Bf16Rounds(rounds);
    case PeakKernel::kNone:
      break;
  }
  return 0.0f;
}

}  // namespace internal

// One trial: `threads` threads run `rounds` rounds each; the FLOP of all of
// them over the wall time from the first start to the last end, in GFLOP/s.
// 0 for kNone.
inline double MeasureGflops(PeakKernel kernel, int threads, int64_t rounds) {
  if (kernel == PeakKernel::kNone || threads <= 0) return 0.0;
  std::vector<float> sinks(threads, 0.0f);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&sinks, kernel, rounds, t] {
      sinks[t] = internal::RunRounds(kernel, rounds);
    });
  }
  for (std::thread& worker : workers) worker.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  volatile float sink = 0.0f;
  for (float s : sinks) sink = sink + s;
  return internal::FlopPerRound(kernel) * rounds * threads / seconds / 1e9;
}

// The best of `trials` trials of about 50 ms each.
inline double PeakGflops(PeakKernel kernel, int threads, int trials = 7) {
  double best = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    best = std::max(best, MeasureGflops(kernel, threads, 1 << 24));
  }
  return best;
}

// The machine's peaks on `threads` threads, measured once per process (at
// the first call) and kept.
struct MachinePeak {
  PeakKernel fp32_kernel = PeakKernel::kNone;
  double fp32_gflops = 0.0;
  double bf16_gflops = 0.0;  // 0 without AVX512-BF16
};

inline const MachinePeak& MeasuredPeak(int threads) {
  static const MachinePeak peak = [threads] {
    MachinePeak p;
    p.fp32_kernel = Fp32PeakKernel();
    p.fp32_gflops = PeakGflops(p.fp32_kernel, threads);
    if (CpuHasAvx512Bf16()) {
      p.bf16_gflops = PeakGflops(PeakKernel::kAvx512Bf16, threads);
    }
    return p;
  }();
  return peak;
}

}  // namespace benchmarks
}  // namespace posesynth

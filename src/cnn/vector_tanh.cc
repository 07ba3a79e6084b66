#include "posesynth/cnn/vector_tanh.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// The Taylor coefficients c_1..c_8 of tanh a / a in s = a^2 (see the header).
constexpr float kTaylor[8] = {-0.3333333333333333f,    0.13333333333333333f,
                              -0.05396825396825397f,   0.021869488536155203f,
                              -0.008863235529902197f,  0.003592128036572481f,
                              -0.0014558343870513183f, 0.000590027440945586f};
// 1/k! for e^r, k = 2..7.
constexpr float kExp[6] = {1.0f / 2,   1.0f / 6,   1.0f / 24,
                           1.0f / 120, 1.0f / 720, 1.0f / 5040};
constexpr float kLog2e = 1.4426950408889634f;
// ln 2 in two parts: k ln2_hi is exact for |k| < 2^11.
constexpr float kLn2Hi = 0.693145751953125f;
constexpr float kLn2Lo = 1.4286068203094172e-06f;
// Adding and subtracting 1.5 * 2^23 rounds a float below 2^22 to an integer.
constexpr float kRound = 12582912.0f;

// One element, branch-free so that the compiler vectorises the loop (the
// file is compiled with -fno-trapping-math, without which both sides of a
// conditional expression may not be computed speculatively).
inline __attribute__((always_inline)) float Tanh(float x) {
  const float a = std::min(std::fabs(x), 10.0f);
  const float s = a * a;
  float p = kTaylor[7];
  for (int k = 6; k >= 0; --k) p = p * s + kTaylor[k];
  const float small = a + a * s * p;

  const float y = 2.0f * a;
  const float k = (y * kLog2e + kRound) - kRound;
  const float r = (y - k * kLn2Hi) - k * kLn2Lo;
  float q = kExp[5];
  for (int j = 4; j >= 0; --j) q = q * r + kExp[j];
  const float exp_r = 1.0f + r + r * r * q;
  // 2^k from its exponent bits (0 <= k <= 29).
  const float two_k =
      __builtin_bit_cast(float, (static_cast<int32_t>(k) + 127) << 23);
  const float large = 1.0f - 2.0f / (exp_r * two_k + 1.0f);

  const float t = std::copysign(a < 0.55f ? small : large, x);
  return x != x ? x : t;
}

inline __attribute__((always_inline)) void TanhLoop(float* values,
                                                    int64_t count) {
  for (int64_t i = 0; i < count; ++i) values[i] = Tanh(values[i]);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define POSESYNTH_TANH_DISPATCH 1
__attribute__((target("avx512f"))) void TanhAvx512(float* values,
                                                   int64_t count) {
  TanhLoop(values, count);
}
__attribute__((target("avx2,fma"))) void TanhAvx2(float* values,
                                                  int64_t count) {
  TanhLoop(values, count);
}
#endif
void TanhSse2(float* values, int64_t count) { TanhLoop(values, count); }

using TanhKernel = void (*)(float*, int64_t);

TanhKernel KernelOf(VectorIsa isa) {
#ifdef POSESYNTH_TANH_DISPATCH
  if (isa == VectorIsa::kAvx512) return TanhAvx512;
  if (isa == VectorIsa::kAvx2) return TanhAvx2;
#endif
  return TanhSse2;
}

VectorIsa BestIsa() {
  for (VectorIsa isa : {VectorIsa::kAvx512, VectorIsa::kAvx2}) {
    if (VectorIsaSupported(isa)) return isa;
  }
  return VectorIsa::kSse2;
}

void Run(TanhKernel kernel, float* values, int64_t count) {
  // A grain of 64k floats (256 kB): far above the cost of waking a thread.
  at::parallel_for(0, count, int64_t{1} << 16, [&](int64_t begin, int64_t end) {
    kernel(values + begin, end - begin);
  });
}

}  // namespace

bool VectorIsaSupported(VectorIsa isa) {
  if (isa == VectorIsa::kSse2) return true;
#ifdef POSESYNTH_TANH_DISPATCH
  __builtin_cpu_init();
  if (isa == VectorIsa::kAvx512) return __builtin_cpu_supports("avx512f");
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

void TanhInPlace(float* values, int64_t count) {
  static const TanhKernel kernel = KernelOf(BestIsa());
  Run(kernel, values, count);
}

void TanhInPlace(float* values, int64_t count, VectorIsa isa) {
  if (!VectorIsaSupported(isa)) {
    throw Error("TanhInPlace: this CPU lacks the instruction set asked for");
  }
  Run(KernelOf(isa), values, count);
}

}  // namespace posesynth

#pragma once

#include <cstdint>

namespace posesynth {

// values[i] = tanh(values[i]) for i < count, vectorised for the CPU it runs
// on (AVX-512F, AVX2 with FMA, or SSE2, chosen at run time) and shared out
// to torch's intra-op threads. libtorch's tanh costs about 2 ns per float
// and core here, 15% of a paper-size forward pass; this one 0.3 ns with
// AVX-512 (tests/benchmarks/cnn_benchmark.cc, docs/performance.md). It
// agrees with tanh to within 1.8e-7 of the result (1.5 ulp), keeps the sign
// of zeros and returns NaN for NaN.
//
// With a = min(|x|, 10) and s = a^2:
//   a < 0.55:  tanh a = a (1 + c_1 s + ... + c_8 s^8), the Taylor series
//              c_n = 2^(2n+2) (2^(2n+2) - 1) B_(2n+2) / (2n+2)!
//              (B the Bernoulli numbers), truncated after a^17: the first
//              omitted term is below 5e-9 of tanh a;
//   a >= 0.55: tanh a = 1 - 2 / (e^(2a) + 1), e^y = 2^k e^r with
//              k = round(y / ln 2) and |r| <= ln(2) / 2 by Taylor to r^7
//              (omitted term below 6e-9): the result is at least 0.5, so
//              the subtraction loses nothing;
// and tanh x = sign(x) tanh a; above 10 the float result is 1 anyway.
void TanhInPlace(float* values, int64_t count);

// The instruction sets of TanhInPlace's kernels.
enum class VectorIsa { kAvx512, kAvx2, kSse2 };
// Whether this CPU (and this build) runs `isa`.
bool VectorIsaSupported(VectorIsa isa);
// TanhInPlace with the kernel of `isa` (for tests and benchmarks); throws
// posesynth::Error when the CPU lacks it.
void TanhInPlace(float* values, int64_t count, VectorIsa isa);

}  // namespace posesynth

#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

// SplitMix64 (Steele et al. 2014): a bijective mixer, so distinct
// (seed, stream) pairs give well-separated seeds for the streams.
uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

Rng::Rng(uint64_t seed) : seed_(seed), engine_(SplitMix64(seed)) {}

double Rng::Uniform(double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(engine_);
}

int Rng::UniformInt(int low, int high) {
  return std::uniform_int_distribution<int>(low, high)(engine_);
}

double Rng::Gaussian(double mean, double sigma) {
  return std::normal_distribution<double>(mean, sigma)(engine_);
}

Rng Rng::Fork(uint64_t stream) const {
  return Rng(SplitMix64(seed_ ^ SplitMix64(stream + 1)));
}

}  // namespace posesynth

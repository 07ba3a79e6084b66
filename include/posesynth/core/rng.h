#pragma once

#include <cstdint>
#include <random>

namespace posesynth {

// The seeded random generator that every random part of posesynth takes
// explicitly, so that a run is reproducible from its seed. Fork(k) gives the
// k-th independent stream (for the k-th thread, image or tree) whose sequence
// depends only on (seed, k), not on scheduling.
class Rng {
 public:
  explicit Rng(uint64_t seed);

  uint64_t seed() const { return seed_; }
  std::mt19937_64& engine() { return engine_; }

  double Uniform(double low = 0.0, double high = 1.0);
  int UniformInt(int low, int high);  // in [low, high]
  double Gaussian(double mean = 0.0, double sigma = 1.0);
  Rng Fork(uint64_t stream) const;

 private:
  uint64_t seed_;
  std::mt19937_64 engine_;
};

}  // namespace posesynth

#pragma once

#include <cstdint>
#include <vector>

#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"
#include "posesynth/energy/energy.h"
#include "posesynth/estimate/preemptive_ranking.h"

namespace posesynth {

// The hypothesis stage of Brachmann et al. 2014 (Sec. 3.3), defaults as in
// the paper and configs/paper.flags.
struct HypothesisConfig {
  int num_hypotheses = 210;       // hypotheses kept
  int64_t max_attempts = 210000;  // triplets drawn at most
  // A hypothesis is kept when every pair of its triplet agrees:
  //   |H X_i - Y_i| <= max_residual_diameters * diameter_mm.
  double max_residual_diameters = 0.05;
  // The second and third pixel are drawn within this many projected
  // diameters of the first (see CorrespondenceSampler).
  double sample_radius_diameters = 0.5;
  double min_separation_px = 2.0;
  // Before the energy: the hypotheses of most consensus on sampled
  // correspondences (off by default: the paper scores all of them).
  PreemptiveRankingConfig preemptive;
};

struct Hypotheses {
  std::vector<Pose> poses;
  int64_t attempts = 0;
};

// RANSAC hypotheses: CorrespondenceSampler drives HypothesisRansac with
// RigidTransformEstimator; then, when config.preemptive.keep is set, the
// ones KeepMostConsistent keeps (their number is config.num_hypotheses
// drawn, config.preemptive.keep returned). Throws posesynth::Error on a config
// that cannot work (num_hypotheses < 1, max_attempts < num_hypotheses,
// non-positive thresholds) or an observation without model or prediction.
Hypotheses GenerateHypotheses(const Observation& observation,
                              const HypothesisConfig& config, Rng& rng);

}  // namespace posesynth

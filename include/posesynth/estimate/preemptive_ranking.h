#pragma once

#include <vector>

#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"
#include "posesynth/estimate/correspondence_sampler.h"

namespace posesynth {

// Preemptive scoring (after Nister 2003's preemptive RANSAC): the energy
// renders every hypothesis it scores, a correspondence costs a transform.
// So before the energy, each hypothesis H is scored by its consensus on one
// shared set of num_samples correspondences (x_j, y_j) that the sampler
// draws (pixel ~ p(c | pixel), one tree's coordinates each),
//   n(H) = #{ j : |H y_j - x_j| < inlier_mm },
// and only the `keep` of most consensus go on to the energy.
struct PreemptiveRankingConfig {
  int keep = 0;  // hypotheses the energy scores; 0: all of them
  int num_samples = 1000;
  double inlier_mm = 20.0;  // inlier refinement's threshold (Brachmann 2014)
};

// The `keep` poses of most consensus, in decreasing consensus (ties in the
// order given); all of `poses`, unchanged, when keep is 0 or not below
// their number. Throws posesynth::Error on keep < 0, num_samples < 1 or
// inlier_mm <= 0.
std::vector<Pose> KeepMostConsistent(const std::vector<Pose>& poses,
                                     const CorrespondenceSampler& sampler,
                                     const PreemptiveRankingConfig& config,
                                     Rng& rng);

}  // namespace posesynth

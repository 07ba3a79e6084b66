#pragma once

#include <string>
#include <vector>

#include "posesynth/core/rng.h"
#include "posesynth/energy/energy.h"
#include "posesynth/estimate/scored_pose.h"

namespace posesynth {

// What follows the RANSAC hypothesis stage of the PoseEstimator: from the
// scored hypotheses (sorted by increasing energy) to the final estimate.
// "none" takes the best hypothesis; "inlier" is Brachmann et al. 2014's
// inlier re-estimation of the best 25; Ceres and other schemes refine
// continuously. A scheme never returns a pose of higher energy than the best
// hypothesis it was given.
class RefinementScheme {
 public:
  virtual ~RefinementScheme() = default;
  virtual std::string name() const = 0;
  virtual ScoredPose Refine(const Observation& observation, Energy& energy,
                            const std::vector<ScoredPose>& hypotheses,
                            Rng& rng) = 0;

  // The poses among which Refine chooses its result by `energy`, each with
  // its energy: for "inlier", the refined hypotheses; for the others, Refine's
  // result alone. A PoseEstimator with a separate decision energy rescores
  // these and keeps the lowest.
  virtual std::vector<ScoredPose> Candidates(
      const Observation& observation, Energy& energy,
      const std::vector<ScoredPose>& hypotheses, Rng& rng) {
    return {Refine(observation, energy, hypotheses, rng)};
  }
};

}  // namespace posesynth

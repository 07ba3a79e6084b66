#pragma once

#include <memory>
#include <string>
#include <vector>

#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/refinement_scheme.h"

namespace posesynth {

// The scheme "ceres": the Ceres stage (ceres_refinement.h) from each of the
// num_starts lowest-energy hypotheses; the estimate is the pose of lowest
// energy among the refined poses and the best hypothesis.
class CeresScheme : public RefinementScheme {
 public:
  CeresScheme(const CeresRefinementOptions& options, int num_starts);

  std::string name() const override { return "ceres"; }
  ScoredPose Refine(const Observation& observation, Energy& energy,
                    const std::vector<ScoredPose>& hypotheses,
                    Rng& rng) override;

 private:
  CeresRefinement refinement_;
  int num_starts_;
};

// A scheme followed by another: "inlier+ceres" is Brachmann et al. 2014's
// inlier re-estimation, then the Ceres stage on its winner. The second
// scheme is given the first one's estimate together with the hypotheses,
// sorted by energy, so that its best start is the first's estimate. Since
// neither returns a pose worse than its best input, neither does the chain.
class ChainedScheme : public RefinementScheme {
 public:
  ChainedScheme(std::unique_ptr<RefinementScheme> first,
                std::unique_ptr<RefinementScheme> second);

  std::string name() const override;  // "<first>+<second>"
  ScoredPose Refine(const Observation& observation, Energy& energy,
                    const std::vector<ScoredPose>& hypotheses,
                    Rng& rng) override;

 private:
  std::unique_ptr<RefinementScheme> first_;
  std::unique_ptr<RefinementScheme> second_;
};

}  // namespace posesynth

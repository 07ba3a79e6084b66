#pragma once

#include <string>
#include <vector>

#include "posesynth/core/metropolis_proposal.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/refinement_scheme.h"

namespace posesynth {

// Settings of the scheme "anneal".
struct AnnealingOptions {
  int num_chains = 4;  // distinct starting hypotheses
  int steps = 50;      // Metropolis steps per chain
  // Temperatures, as multiples of the energy spread of the hypotheses
  // (median minus lowest energy), so that one setting suits energies of any
  // scale; geometric from initial to final.
  double initial_temperature = 0.5;
  double final_temperature = 0.005;
  // Proposal sigmas (Krull et al. 2015, Sec. 3.4), geometric from initial
  // to final over the steps.
  ProposalSigmas initial_sigmas{0.1, 10.0};  // rad, mm
  ProposalSigmas final_sigmas{0.01, 1.0};
  // Two starts are distinct when their centres are farther apart than
  // min_separation_diameters * diameter or their rotations differ by more
  // than min_separation_deg.
  double min_separation_diameters = 0.1;
  double min_separation_deg = 20.0;

  // Throws posesynth::Error naming the bad option.
  void Validate() const;
};

// The scheme "anneal", aimed at the optimiser failures of Krull et al.
// 2015, Sec. 5 (estimates of higher energy than the ground truth): the
// hypotheses of lowest energy often all sit in one wrong basin, and local
// refinement cannot leave it. So:
//  1. starts: the lowest-energy hypotheses, greedily skipping any that is
//     not distinct from one already taken (num_chains of them, or fewer);
//  2. one Metropolis chain per start (the proposal of Sec. 3.4), accepting
//     H' with probability min(1, exp((E(H) - E(H')) / T_s)), temperature
//     and proposal sigmas falling geometrically over the steps, s = 0..S-1:
//       T_s = T_0 (T_S-1 / T_0)^(s / (S - 1))   (likewise the sigmas),
//     the chains run in lock step, their proposals scored in one batch;
//  3. the Ceres stage from the lowest-energy pose any chain visited.
// The estimate is the lowest-energy pose seen (never worse than the best
// hypothesis).
class AnnealingScheme : public RefinementScheme {
 public:
  AnnealingScheme(const AnnealingOptions& options,
                  const CeresRefinementOptions& ceres_options);

  std::string name() const override { return "anneal"; }
  ScoredPose Refine(const Observation& observation, Energy& energy,
                    const std::vector<ScoredPose>& hypotheses,
                    Rng& rng) override;

  // Step 1 above: indices into hypotheses (sorted by energy).
  std::vector<int> DistinctStarts(const std::vector<ScoredPose>& hypotheses,
                                  double diameter_mm) const;

 private:
  AnnealingOptions options_;
  CeresRefinement ceres_;
};

}  // namespace posesynth

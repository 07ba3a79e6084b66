#pragma once

#include <memory>
#include <string>
#include <vector>

#include "posesynth/estimate/annealing_scheme.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/refinement_scheme.h"

namespace posesynth {

// The settings of every refinement scheme the factory knows. The defaults
// are Brachmann et al. 2014's inlier re-estimation (Sec. 3.3 "Refinement"),
// also in configs/paper.flags.
struct RefinementConfig {
  // "inlier": the best inlier_num_refined hypotheses are refined; a pixel of
  // the rendered mask is an inlier when some tree's predicted coordinate y
  // satisfies |H y - x_camera| < inlier_threshold_mm; at most
  // inlier_max_steps re-estimations, stopping on fewer than
  // inlier_min_inliers inliers or when the energy no longer falls.
  int inlier_num_refined = 25;
  double inlier_threshold_mm = 20.0;
  int inlier_max_steps = 100;
  int inlier_min_inliers = 3;
  // Largest side (px) of the window in which the mask is rendered to find
  // the inliers; a larger projected object is sampled on this grid.
  int inlier_window_px = 200;
  // Meshes rendered for the inlier search are decimated to this size.
  int inlier_max_triangles = 10000;
  // "ceres", "inlier+ceres", "anneal": the Ceres stage (ceres_refinement.h)
  // from the best ceres_num_starts hypotheses ("ceres") or from the inlier
  // winner; "anneal" (annealing_scheme.h) polishes with the same stage.
  CeresRefinementOptions ceres;
  int ceres_num_starts = 1;
  AnnealingOptions anneal;
};

// The schemes by name: "none" (the best hypothesis), "inlier" (Brachmann
// et al. 2014's inlier re-estimation), "ceres" (CeresScheme), "inlier+ceres"
// (ChainedScheme of the two) and "anneal" (AnnealingScheme). Throws
// posesynth::Error naming the known schemes for any other name.
std::unique_ptr<RefinementScheme> MakeRefinementScheme(
    const std::string& name, const RefinementConfig& config);

// The names MakeRefinementScheme accepts, in the order listed above.
std::vector<std::string> RefinementSchemeNames();

}  // namespace posesynth

#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "posesynth/energy/object_renderer.h"
#include "posesynth/estimate/refinement_scheme.h"
#include "posesynth/estimate/refinement_scheme_factory.h"

namespace posesynth {

// The inlier re-estimation of Brachmann et al. 2014 (Sec. 3.3): for each of
// the best inlier_num_refined hypotheses H,
//   repeat at most inlier_max_steps times:
//     I = { (y_t(p), x(p)) : p in the rendered mask of H with depth, t the
//           tree minimising |H y_t(p) - x(p)|, and that distance
//           < inlier_threshold_mm }       (x(p): the camera point of p)
//     stop if |I| < inlier_min_inliers
//     H' = Kabsch(I); keep H <- H' only if E(H') < E(H), else stop.
// The refined pose of lowest energy (or an unrefined hypothesis, if lower)
// is the estimate.
class InlierRefinement : public RefinementScheme {
 public:
  explicit InlierRefinement(const RefinementConfig& config);

  std::string name() const override { return "inlier"; }
  ScoredPose Refine(const Observation& observation, Energy& energy,
                    const std::vector<ScoredPose>& hypotheses,
                    Rng& rng) override;
  // The best inlier_num_refined hypotheses, each refined as above.
  std::vector<ScoredPose> Candidates(const Observation& observation,
                                     Energy& energy,
                                     const std::vector<ScoredPose>& hypotheses,
                                     Rng& rng) override;

  // One hypothesis refined as above.
  ScoredPose RefineOne(const Observation& observation, Energy& energy,
                       const ScoredPose& hypothesis);

  // The inlier pairs of `pose` (object points, camera points).
  void FindInliers(const Observation& observation, const Pose& pose,
                   std::vector<Eigen::Vector3d>* object_points_mm,
                   std::vector<Eigen::Vector3d>* camera_points_mm);

 private:
  RefinementConfig config_;
  ObjectRenderer renderer_;
};

// The scheme "none": the best hypothesis as it is.
class NoRefinement : public RefinementScheme {
 public:
  std::string name() const override { return "none"; }
  ScoredPose Refine(const Observation& observation, Energy& energy,
                    const std::vector<ScoredPose>& hypotheses,
                    Rng& rng) override;
};

}  // namespace posesynth

#pragma once

#include <limits>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/io/bop_results.h"

namespace posesynth {

// The evaluation of one ground-truth object instance: the errors of the pose
// estimate matched to it (NaN without one) and whether it is correct by the
// paper's criterion (Krull et al. 2015, Sec. 4.1).
struct InstanceEvaluation {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  int gt_index = 0;  // position in the image's list in scene_gt.json
  bool has_estimate = false;
  double score = kNaN;
  double add_mm = kNaN;
  double adds_mm = kNaN;
  double mssd_mm = kNaN;
  double mspd_px = kNaN;
  double rotation_error_deg = kNaN;
  double translation_error_mm = kNaN;
  double visib_fract = kNaN;  // from scene_gt_info.json; NaN when unknown
  bool correct = false;
};

// Matches the pose estimates of one object in one image to its ground-truth
// instances and evaluates the matches, as BOP does for several instances
// (bop_toolkit, pose_matching.match_poses):
//  - only the n estimates with the highest scores count, n = truths.size();
//  - in the order of decreasing score (ties: input order), an estimate takes
//    the not yet matched instance with the lowest criterion error (ADD, or
//    ADD-S for a symmetric model) below the threshold
//    correct_fraction_of_diameter * diameter; those matches are correct;
//  - estimates left over then take, in the same order, the remaining
//    instance with the lowest criterion error, so that their errors are
//    reported; these are wrong (all their errors are above the threshold);
//  - instances left without an estimate are wrong, with NaN errors.
// Returns one InstanceEvaluation per truth, in the order of `truths`, with
// the errors, score, has_estimate and correct set (the ids, gt_index and
// visib_fract are the caller's). *num_unmatched_estimates (if given) gets the
// number of estimates matched to no instance.
std::vector<InstanceEvaluation> MatchEstimatesToInstances(
    const PoseErrors& errors, const Camera& camera,
    const std::vector<Pose>& truths, const std::vector<PoseEstimate>& estimates,
    double correct_fraction_of_diameter,
    int* num_unmatched_estimates = nullptr);

}  // namespace posesynth

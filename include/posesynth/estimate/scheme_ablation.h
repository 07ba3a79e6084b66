#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "posesynth/core/pose.h"
#include "posesynth/energy/energy.h"
#include "posesynth/estimate/ablation_summary.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/estimate/refinement_scheme.h"
#include "posesynth/eval/pose_errors.h"

namespace posesynth {

// The random stream of one annotated instance in an ablation:
//   key = scene_id << 40 | im_id << 8 | gt_index,
// so that an instance draws the same numbers whichever instances, frames or
// threads run beside it.
uint64_t AblationInstanceKey(int scene_id, int im_id, int gt_index);

// The ablation of posesynth_ablate on one instance of obj_id: the
// estimator's scored hypotheses, drawn from Rng(seed).Fork(2 key), refined
// by each of `schemes` from its own copy of Rng(seed).Fork(2 key + 1), each
// estimate judged against `truth` by `errors` (ADD/ADD-S < 10% of the
// diameter) and, with E(truth), by the estimator's energy. One record per
// scheme, in order; without hypotheses each record is wrong and holds the
// energy of the identity pose.
std::vector<AblationRecord> AblateSchemes(
    PoseEstimator& estimator,
    const std::vector<std::unique_ptr<RefinementScheme>>& schemes,
    const Observation& observation, int obj_id, const Pose& truth,
    const PoseErrors& errors, uint64_t seed, uint64_t key);

}  // namespace posesynth

#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "posesynth/eval/instance_matching.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_results.h"

namespace posesynth {

// Which ground-truth instances an evaluation covers and its criterion.
struct EvaluationOptions {
  std::string split = "test";
  std::vector<int> obj_ids;    // empty: every object in the ground truth
  std::vector<int> scene_ids;  // empty: every scene of the split
  // (scene_id, im_id) of the images evaluated within those scenes, e.g. one
  // shard's; empty: every image.
  std::set<std::pair<int, int>> images;
  double correct_fraction_of_diameter = kPaperCorrectFractionOfDiameter;
  bool show_progress = false;  // a ProgressBar over the images
};

// The evaluation of a BOP results file against a dataset: one record per
// ground-truth instance of the chosen scenes and objects (the protocol of
// Brachmann et al. 2014 that Krull et al. 2015, Sec. 4.1 follow: the percentage
// of instances with a correct pose; a missing estimate is wrong).
struct Evaluation {
  std::vector<InstanceEvaluation> instances;  // by scene, image, gt_index
  double correct_fraction_of_diameter = kPaperCorrectFractionOfDiameter;
  // Estimates of evaluated images and objects matched to no instance (beyond
  // the number of instances, or for an object absent from the image).
  int num_unmatched_estimates = 0;
  // Estimates of scenes, images or objects outside the evaluation.
  int num_ignored_estimates = 0;
};

// Evaluates `estimates` against the ground truth of `dataset` (scene_gt.json,
// scene_camera.json, scene_gt_info.json for visib_fract when present), with
// the models_eval/ meshes (LoadEvalModel); within each image and object the
// estimates are matched to instances by MatchEstimatesToInstances. Throws
// posesynth::Error naming the file at fault, or the scene or object of the
// options that the dataset does not have, and when there is nothing to
// evaluate (a split without scenes, or without an instance of the objects).
Evaluation EvaluatePoseEstimates(const BopDataset& dataset,
                                 const std::vector<PoseEstimate>& estimates,
                                 const EvaluationOptions& options);

// One CSV row per instance:
//   scene_id,im_id,obj_id,gt_index,score,add_mm,adds_mm,mssd_mm,mspd_px,
//   rotation_error_deg,translation_error_mm,visib_fract,correct
// with "nan" for a missing value and correct as 0/1. Creates missing parent
// directories; throws posesynth::Error when the file cannot be written.
void WriteInstanceEvaluationsCsv(
    const std::string& path, const std::vector<InstanceEvaluation>& instances);
extern const char kInstanceEvaluationsCsvHeader[];

}  // namespace posesynth

#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/eval/bop19_score.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_results.h"
#include "posesynth/io/bop_targets.h"

namespace posesynth {

// The depth (CV_32FC1, mm, 0 = none) of the models_eval/ mesh of obj_id
// rendered alone at `pose` over the whole image of `camera`: the caller's
// renderer (the render module sits above this one).
using DepthRenderFunction =
    std::function<cv::Mat(int obj_id, const Pose& pose, const Camera& camera)>;
// Makes one thread's DepthRenderFunction (a renderer serves one thread).
using DepthRendererFactory = std::function<DepthRenderFunction()>;

struct Bop19Options {
  std::string split = "test";
  Bop19Thresholds thresholds;
  bool show_progress = false;  // a ProgressBar over the targets
  int num_threads = 1;         // images evaluated in parallel
};

// BOP 2019's evaluation of a results file on the targets of a
// test_targets_bop19.json, as the BOP toolkit's scripts/eval_bop19_pose.py
// (with n_top = -1) computes it: per target, the inst_count estimates of
// the object in the image with the highest scores; their VSD against every
// instance of the object in the image (depth renders at both poses and the
// image's depth), MSSD and MSPD (symmetries of models_info.json); the
// scores of ScoreBop19.
struct Bop19Evaluation {
  Bop19Thresholds thresholds;         // the options' (VSD's taus name columns)
  std::vector<TargetErrors> targets;  // in the targets file's order
  Bop19Score score;
  int num_estimates = 0;               // read
  int num_estimates_used = 0;          // of targets, within inst_count
  int num_estimates_beyond_count = 0;  // of targets, beyond inst_count
  int num_estimates_of_no_target = 0;  // another image of a target object
};

// The result does not depend on num_threads. Throws posesynth::Error naming
// `targets_path` for a target whose scene or
// image the split lacks, naming `results_path` for an estimate of an object
// that no target asks for, and naming the dataset's file for a frame without
// depth or without scene_gt_info.json (visib_fract decides what counts).
Bop19Evaluation EvaluateBop19(const BopDataset& dataset,
                              const std::vector<PoseEstimate>& estimates,
                              const std::string& results_path,
                              const std::vector<BopTarget>& targets,
                              const std::string& targets_path,
                              const Bop19Options& options,
                              const DepthRendererFactory& make_renderer);

// One CSV row per estimate and instance of its target:
//   scene_id,im_id,obj_id,est_rank,score,gt_index,gt_valid,
//   vsd_<tau>... (one column per tau),mssd_mm,mspd_px
// est_rank 0 for the target's highest score. Throws posesynth::Error when the
// file cannot be written.
void WriteBop19ErrorsCsv(const std::string& path,
                         const Bop19Evaluation& evaluation);

// The printed table: AR_VSD, AR_MSSD, AR_MSPD and AR per object and for
// all targets.
std::string FormatBop19Table(const Bop19Score& score);

}  // namespace posesynth

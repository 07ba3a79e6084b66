#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "posesynth/energy/energy.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/io/bop_results.h"

namespace posesynth {

// One annotated instance as EstimateDataset ran it.
struct InstanceEstimate {
  int gt_index = 0;  // in the frame's scene_gt list
  // The BOP result: scene, image and object ids, the pose, score = -E and
  // time_s = the wall time of its image (the forest and every estimate in
  // it, as BOP counts time per image).
  PoseEstimate result;
  bool estimated = false;  // false: the estimator threw, see failure
  std::string failure;     // why there is no estimate (no hypothesis)
  EstimateStats stats;
  double forest_s = 0.0;  // the frame's forest prediction
};

// What one thread of EstimateDataset estimates with, made by the caller
// once per thread (energies are used by one thread at a time).
struct EstimatorThread {
  // The energies the estimator refers to, owned here (and destroyed after
  // it).
  std::vector<std::unique_ptr<Energy>> energies;
  std::unique_ptr<PoseEstimator> estimator;
  // Called before each instance is estimated with its ground truth (for
  // OracleEnergy::SetTruth, a diagnostic); may be empty.
  std::function<void(const GroundTruthInstance& truth)> before_instance;
  // Called on the calling thread of EstimateDataset after each frame with
  // the frame's instances (for overlays; the first thread's only); may be
  // empty.
  std::function<void(const Frame& frame,
                     const std::vector<InstanceEstimate>& instances)>
      after_frame;
};
using EstimatorThreadFactory = std::function<EstimatorThread()>;

// Every instance of a run, frame by frame in the order of the frames given,
// each frame's in scene_gt order.
struct DatasetEstimates {
  std::vector<InstanceEstimate> instances;

  // The BOP results of the instances estimated, in the same order.
  std::vector<PoseEstimate> Results() const;
  // "scene S image I object O: <why>" for each instance without estimate.
  std::vector<std::string> Failures() const;
};

// Runs PoseEstimator::Estimate on every selected instance of `frames` for
// latency, as a robot needs it (RunFramesInTurn): one frame after another,
// the forest and then the frame's instances shared out to
// inputs.num_threads threads, each with one of the inputs.num_threads
// EstimatorThreads made by make_thread (on the calling thread, before the
// first frame). Instance g of frames[k] draws from
// Rng(seed).Fork(frames[k].index).Fork(g), so that the estimates are the
// same whatever the shard or the number of threads; its time_s is the wall
// time of the image, forest included. An instance for which the estimator
// throws posesynth::Error gets no estimate and its message; any other error
// stops the run.
DatasetEstimates EstimateDataset(const DatasetRunInputs& inputs,
                                 const std::vector<FrameToRun>& frames,
                                 uint64_t seed,
                                 const EstimatorThreadFactory& make_thread);

}  // namespace posesynth

#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "posesynth/energy/energy.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_targets.h"

namespace posesynth {

// A frame of a split that a run visits.
struct FrameToRun {
  int scene_id = 0;
  int im_id = 0;
  // Its place in the split's frame list (ListFrames): a program that draws
  // frame k's random numbers from Rng(seed).Fork(k) gets the same numbers
  // whatever the shard or thread that runs it.
  int64_t index = 0;
  // The annotated instances to run, as indices into the frame's scene_gt
  // list; unset: every instance of the run's objects.
  std::optional<std::vector<int>> gt_indices;
};

// The frames of `split`, scene by scene and image by image in increasing id
// order, the first max_frames of them (0: all); index counts from 0.
std::vector<FrameToRun> ListFrames(const BopDataset& dataset,
                                   const std::string& split,
                                   int max_frames = 0);

// The shard-th of num_shards contiguous blocks of `frames`: frames
// [n*shard/num_shards, n*(shard+1)/num_shards), so that the shards in order
// concatenate to `frames`. Throws posesynth::Error unless
// 0 <= shard < num_shards.
std::vector<FrameToRun> ShardOfFrames(const std::vector<FrameToRun>& frames,
                                      int shard, int num_shards);

// The frames of `frames` that hold an annotated instance of obj_ids, each
// with its instances of them selected (gt_indices), in frame order; with
// max_instances > 0, the first max_instances such instances only. Loads
// each frame (its images too) until the count is reached.
std::vector<FrameToRun> SelectInstances(const BopDataset& dataset,
                                        const std::string& split,
                                        const std::vector<FrameToRun>& frames,
                                        const std::vector<int>& obj_ids,
                                        int max_instances = 0);

// The frames of `frames` that a target of test_targets_bop19.json names,
// each with the first inst_count annotated instances of each target object
// selected (gt_indices), in frame order: what the BOP Challenge asks to
// estimate. Throws posesynth::Error naming targets_path for a target whose
// image is not among `frames`.
std::vector<FrameToRun> SelectTargets(const BopDataset& dataset,
                                      const std::string& split,
                                      const std::vector<FrameToRun>& frames,
                                      const std::vector<BopTarget>& targets,
                                      const std::string& targets_path);

// What a run needs besides its frames. Holds references: the caller keeps
// the dataset, forest and models alive for the run.
struct DatasetRunInputs {
  const BopDataset* dataset = nullptr;
  std::string split = "test";
  const Forest* forest = nullptr;
  // The objects whose instances are run, with the models the energies
  // render; every one must be known to the forest.
  const std::map<int, ObjectModel>* models = nullptr;
  int num_threads = 1;
  // Label of the progress bar on stderr (one step per frame); empty: none.
  std::string progress_label;
};

// One frame as a worker receives it: loaded, with its forest prediction
// (predicted once for all its instances) and the instances to run.
struct PredictedFrame {
  // The observation x of instance gt_index: the frame's camera and depth,
  // the prediction and model of its object.
  Observation ObservationOf(int gt_index) const;

  size_t position = 0;  // in the frames given to RunFrames
  const FrameToRun* id = nullptr;
  const Frame* frame = nullptr;
  const ForestPrediction* prediction = nullptr;
  const std::map<int, ObjectModel>* models = nullptr;  // the run's
  double forest_s = 0.0;        // seconds of Forest::Predict
  std::vector<int> gt_indices;  // into frame->gt: the instances to run
};

// Processes one predicted frame on the thread that made it.
using FrameWorker = std::function<void(const PredictedFrame& frame)>;

// The frame loop of the estimating programs: the frames are shared out to
// inputs.num_threads threads by core/ParallelFor; on each, make_worker()
// runs once and makes that thread's worker (its own energies and
// estimator), and then for each of its frames the frame is loaded, the
// forest predicts it (one thread per frame) and the worker receives it,
// even when no instance of the objects is in it. One error path: the first
// exception (a frame without rgb or depth is posesynth::Error naming its
// scene directory) stops the run and is rethrown here.
void RunFrames(const DatasetRunInputs& inputs,
               const std::vector<FrameToRun>& frames,
               const std::function<FrameWorker()>& make_worker);

// The frame loop for latency: the frames one after another, each loaded,
// predicted by the forest on inputs.num_threads threads and handed to `work`
// on the calling thread, which may share the frame's instances out to
// threads of its own. Same errors and progress bar as RunFrames.
void RunFramesInTurn(const DatasetRunInputs& inputs,
                     const std::vector<FrameToRun>& frames,
                     const FrameWorker& work);

}  // namespace posesynth

#include "posesynth/estimate/dataset_runner.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>

#include "posesynth/core/error.h"
#include "posesynth/core/parallel_for.h"
#include "posesynth/core/progress_bar.h"

namespace posesynth {

std::vector<FrameToRun> ListFrames(const BopDataset& dataset,
                                   const std::string& split, int max_frames) {
  std::vector<FrameToRun> frames;
  for (const int scene_id : dataset.SceneIds(split)) {
    for (const int im_id : dataset.ImageIds(split, scene_id)) {
      if (max_frames > 0 && static_cast<int>(frames.size()) >= max_frames) {
        return frames;
      }
      FrameToRun frame;
      frame.scene_id = scene_id;
      frame.im_id = im_id;
      frame.index = static_cast<int64_t>(frames.size());
      frames.push_back(frame);
    }
  }
  return frames;
}

std::vector<FrameToRun> ShardOfFrames(const std::vector<FrameToRun>& frames,
                                      int shard, int num_shards) {
  if (num_shards < 1 || shard < 0 || shard >= num_shards) {
    throw Error("shard " + std::to_string(shard) + " of " +
                std::to_string(num_shards) +
                ": the shard must lie in [0, number of shards)");
  }
  const size_t begin = frames.size() * shard / num_shards;
  const size_t end = frames.size() * (shard + 1) / num_shards;
  return std::vector<FrameToRun>(frames.begin() + begin, frames.begin() + end);
}

std::vector<FrameToRun> SelectInstances(const BopDataset& dataset,
                                        const std::string& split,
                                        const std::vector<FrameToRun>& frames,
                                        const std::vector<int>& obj_ids,
                                        int max_instances) {
  std::vector<FrameToRun> selected;
  int num_instances = 0;
  for (const FrameToRun& id : frames) {
    if (max_instances > 0 && num_instances >= max_instances) break;
    const Frame frame = dataset.LoadFrame(split, id.scene_id, id.im_id);
    std::vector<int> gt_indices;
    for (int g = 0; g < static_cast<int>(frame.gt.size()); ++g) {
      if (max_instances > 0 && num_instances >= max_instances) break;
      if (std::find(obj_ids.begin(), obj_ids.end(), frame.gt[g].obj_id) ==
          obj_ids.end()) {
        continue;
      }
      gt_indices.push_back(g);
      ++num_instances;
    }
    if (gt_indices.empty()) continue;
    selected.push_back(id);
    selected.back().gt_indices = gt_indices;
  }
  return selected;
}

std::vector<FrameToRun> SelectTargets(const BopDataset& dataset,
                                      const std::string& split,
                                      const std::vector<FrameToRun>& frames,
                                      const std::vector<BopTarget>& targets,
                                      const std::string& targets_path) {
  // inst_count by image and object.
  std::map<std::pair<int, int>, std::map<int, int>> wanted;
  for (const BopTarget& target : targets) {
    wanted[{target.scene_id, target.im_id}][target.obj_id] = target.inst_count;
  }
  std::vector<FrameToRun> selected;
  for (const FrameToRun& id : frames) {
    const auto image = wanted.find({id.scene_id, id.im_id});
    if (image == wanted.end()) continue;
    const Frame frame = dataset.LoadFrame(split, id.scene_id, id.im_id);
    std::map<int, int> left = image->second;
    std::vector<int> gt_indices;
    for (int g = 0; g < static_cast<int>(frame.gt.size()); ++g) {
      const auto count = left.find(frame.gt[g].obj_id);
      if (count == left.end() || count->second == 0) continue;
      --count->second;
      gt_indices.push_back(g);
    }
    wanted.erase(image);
    if (gt_indices.empty()) continue;
    selected.push_back(id);
    selected.back().gt_indices = gt_indices;
  }
  if (!wanted.empty()) {
    const auto& [scene_im, objects] = *wanted.begin();
    throw Error(targets_path + ": image " + std::to_string(scene_im.second) +
                " of scene " + std::to_string(scene_im.first) +
                " is not among the frames of " + dataset.root() + "/" + split);
  }
  return selected;
}

Observation PredictedFrame::ObservationOf(int gt_index) const {
  const int obj_id = frame->gt.at(gt_index).obj_id;
  Observation observation;
  observation.camera = &frame->camera;
  observation.depth_mm = &frame->depth_mm;
  observation.prediction = &prediction->ForObject(obj_id);
  observation.model = &models->at(obj_id);
  return observation;
}

namespace {

// The instances of `frame` that `id` selects: its gt_indices, or every
// instance of an object of `models`.
std::vector<int> SelectedInstances(const FrameToRun& id, const Frame& frame,
                                   const std::map<int, ObjectModel>& models) {
  const int num_gt = static_cast<int>(frame.gt.size());
  if (id.gt_indices) {
    for (const int g : *id.gt_indices) {
      if (g < 0 || g >= num_gt || !models.count(frame.gt[g].obj_id)) {
        throw Error("scene " + std::to_string(id.scene_id) + " image " +
                    std::to_string(id.im_id) + ": instance " +
                    std::to_string(g) +
                    " is not an annotated instance of the run's objects");
      }
    }
    return *id.gt_indices;
  }
  std::vector<int> selected;
  for (int g = 0; g < num_gt; ++g) {
    if (models.count(frame.gt[g].obj_id)) selected.push_back(g);
  }
  return selected;
}

void CheckInputs(const DatasetRunInputs& inputs) {
  if (!inputs.dataset || !inputs.forest || !inputs.models) {
    throw Error("RunFrames needs a dataset, a forest and the objects' models");
  }
}

std::unique_ptr<ProgressBar> MakeProgressBar(
    const DatasetRunInputs& inputs, const std::vector<FrameToRun>& frames) {
  if (inputs.progress_label.empty()) return nullptr;
  return std::make_unique<ProgressBar>(static_cast<int64_t>(frames.size()),
                                       inputs.progress_label, "img");
}

// Loads frames[item], predicts it with the forest on forest_threads threads
// and hands it to `work`.
void RunFrame(const DatasetRunInputs& inputs,
              const std::vector<FrameToRun>& frames, int64_t item,
              int forest_threads, const FrameWorker& work) {
  const BopDataset& dataset = *inputs.dataset;
  const FrameToRun& id = frames[static_cast<size_t>(item)];
  const Frame frame = dataset.LoadFrame(inputs.split, id.scene_id, id.im_id);
  if (frame.depth_mm.empty() || frame.rgb.empty()) {
    throw Error(dataset.ScenePath(inputs.split, id.scene_id) + " image " +
                std::to_string(id.im_id) + ": needs rgb and depth");
  }
  PredictedFrame predicted;
  predicted.gt_indices = SelectedInstances(id, frame, *inputs.models);
  const auto forest_start = std::chrono::steady_clock::now();
  const ForestPrediction prediction =
      inputs.forest->Predict(frame.rgb, frame.depth_mm, forest_threads);
  predicted.forest_s = std::chrono::duration<double>(
                           std::chrono::steady_clock::now() - forest_start)
                           .count();
  predicted.position = static_cast<size_t>(item);
  predicted.id = &id;
  predicted.frame = &frame;
  predicted.prediction = &prediction;
  predicted.models = inputs.models;
  work(predicted);
}

}  // namespace

void RunFrames(const DatasetRunInputs& inputs,
               const std::vector<FrameToRun>& frames,
               const std::function<FrameWorker()>& make_worker) {
  CheckInputs(inputs);
  const std::unique_ptr<ProgressBar> progress = MakeProgressBar(inputs, frames);
  ParallelFor(static_cast<int64_t>(frames.size()), inputs.num_threads,
              [&]() -> ItemWorker {
                const FrameWorker work = make_worker();
                return [&, work](int64_t item) {
                  RunFrame(inputs, frames, item, 1, work);
                  if (progress) progress->Advance();
                };
              });
}

void RunFramesInTurn(const DatasetRunInputs& inputs,
                     const std::vector<FrameToRun>& frames,
                     const FrameWorker& work) {
  CheckInputs(inputs);
  const std::unique_ptr<ProgressBar> progress = MakeProgressBar(inputs, frames);
  for (int64_t item = 0; item < static_cast<int64_t>(frames.size()); ++item) {
    RunFrame(inputs, frames, item, std::max(1, inputs.num_threads), work);
    if (progress) progress->Advance();
  }
}

}  // namespace posesynth

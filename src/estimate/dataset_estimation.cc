#include "posesynth/estimate/dataset_estimation.h"

#include <algorithm>
#include <atomic>
#include <chrono>

#include "posesynth/core/error.h"
#include "posesynth/core/parallel_for.h"
#include "posesynth/core/rng.h"

namespace posesynth {

std::vector<PoseEstimate> DatasetEstimates::Results() const {
  std::vector<PoseEstimate> results;
  for (const InstanceEstimate& instance : instances) {
    if (instance.estimated) results.push_back(instance.result);
  }
  return results;
}

std::vector<std::string> DatasetEstimates::Failures() const {
  std::vector<std::string> failures;
  for (const InstanceEstimate& instance : instances) {
    if (instance.estimated) continue;
    failures.push_back("scene " + std::to_string(instance.result.scene_id) +
                       " image " + std::to_string(instance.result.im_id) +
                       " object " + std::to_string(instance.result.obj_id) +
                       ": " + instance.failure);
  }
  return failures;
}

namespace {

// Instance g (into the frame's scene_gt list) of `predicted`, estimated on
// `thread` with `rng`.
InstanceEstimate EstimateInstance(const PredictedFrame& predicted, int g,
                                  Rng rng, EstimatorThread* thread) {
  const Frame& frame = *predicted.frame;
  const GroundTruthInstance& truth = frame.gt[g];
  InstanceEstimate instance;
  instance.gt_index = g;
  instance.result.scene_id = frame.scene_id;
  instance.result.im_id = frame.im_id;
  instance.result.obj_id = truth.obj_id;
  instance.forest_s = predicted.forest_s;
  if (thread->before_instance) thread->before_instance(truth);
  try {
    const EstimateResult estimate =
        thread->estimator->Estimate(predicted.ObservationOf(g), rng);
    instance.estimated = true;
    instance.stats = estimate.stats;
    instance.result.pose = estimate.estimate.pose;
    instance.result.score = -estimate.estimate.energy;
  } catch (const Error& error) {
    instance.failure = error.what();
  }
  return instance;
}

}  // namespace

DatasetEstimates EstimateDataset(const DatasetRunInputs& inputs,
                                 const std::vector<FrameToRun>& frames,
                                 uint64_t seed,
                                 const EstimatorThreadFactory& make_thread) {
  const int num_threads = std::max(1, inputs.num_threads);
  std::vector<EstimatorThread> threads;
  threads.reserve(num_threads);
  for (int t = 0; t < num_threads; ++t) {
    threads.push_back(make_thread());
    if (!threads.back().estimator) {
      throw Error("EstimateDataset: the thread factory made no estimator");
    }
  }
  DatasetEstimates estimates;
  RunFramesInTurn(inputs, frames, [&](const PredictedFrame& predicted) {
    const auto start = std::chrono::steady_clock::now();
    const Rng frame_rng =
        Rng(seed).Fork(static_cast<uint64_t>(predicted.id->index));
    const std::vector<int>& selected = predicted.gt_indices;
    std::vector<InstanceEstimate> instances(selected.size());
    // ParallelFor makes one worker on each of its num_threads threads: the
    // k-th made takes threads[k].
    std::atomic<size_t> next_thread(0);
    ParallelFor(static_cast<int64_t>(selected.size()), num_threads,
                [&]() -> ItemWorker {
                  EstimatorThread* thread = &threads.at(next_thread++);
                  return [&, thread](int64_t k) {
                    const int g = selected[static_cast<size_t>(k)];
                    instances[static_cast<size_t>(k)] = EstimateInstance(
                        predicted, g, frame_rng.Fork(static_cast<uint64_t>(g)),
                        thread);
                  };
                });
    // BOP's time is per image, wall time: the forest and every estimate.
    const double image_s =
        predicted.forest_s +
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    for (InstanceEstimate& instance : instances) {
      instance.result.time_s = image_s;
    }
    if (threads.front().after_frame) {
      threads.front().after_frame(*predicted.frame, instances);
    }
    for (InstanceEstimate& instance : instances) {
      estimates.instances.push_back(std::move(instance));
    }
  });
  return estimates;
}

}  // namespace posesynth

#include "posesynth/estimate/dataset_estimation.h"

#include <memory>

#include "posesynth/core/error.h"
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

DatasetEstimates EstimateDataset(const DatasetRunInputs& inputs,
                                 const std::vector<FrameToRun>& frames,
                                 uint64_t seed,
                                 const EstimatorThreadFactory& make_thread) {
  // Each frame's instances, written by the one thread that runs the frame.
  std::vector<std::vector<InstanceEstimate>> per_frame(frames.size());
  RunFrames(inputs, frames, [&]() -> FrameWorker {
    auto thread = std::make_shared<EstimatorThread>(make_thread());
    if (!thread->estimator) {
      throw Error("EstimateDataset: the thread factory made no estimator");
    }
    return [&per_frame, seed, thread](const PredictedFrame& predicted) {
      const Frame& frame = *predicted.frame;
      Rng rng = Rng(seed).Fork(static_cast<uint64_t>(predicted.id->index));
      std::vector<InstanceEstimate>& instances = per_frame[predicted.position];
      for (const int g : predicted.gt_indices) {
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
        instances.push_back(instance);
      }
      // BOP's time is per image: the forest plus every estimate in it.
      double image_s = predicted.forest_s;
      for (const InstanceEstimate& instance : instances) {
        if (instance.estimated) image_s += instance.stats.total_s();
      }
      for (InstanceEstimate& instance : instances) {
        instance.result.time_s = image_s;
      }
      if (thread->after_frame) thread->after_frame(frame, instances);
    };
  });
  DatasetEstimates estimates;
  for (std::vector<InstanceEstimate>& instances : per_frame) {
    for (InstanceEstimate& instance : instances) {
      estimates.instances.push_back(std::move(instance));
    }
  }
  return estimates;
}

}  // namespace posesynth

#include "posesynth/train/training_instance.h"

#include <algorithm>
#include <set>

#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/core/rng.h"
#include "posesynth/energy/shifted_depth.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/train/prediction_memory.h"

namespace posesynth {
namespace {

// Whether the frame shows an annotated instance of obj_id, one of `objects`.
bool FrameShows(const Frame& frame,
                const std::map<int, TrainingObject>& objects, int obj_id) {
  if (objects.count(obj_id) == 0) return false;
  for (const GroundTruthInstance& gt : frame.gt) {
    if (gt.obj_id == obj_id) return true;
  }
  return false;
}

}  // namespace

std::vector<TrainingInstance> LoadTrainingInstances(
    const BopDataset& dataset, const std::string& split, int max_images,
    const std::map<int, TrainingObject>& objects, const Forest& forest,
    const std::string& label, const std::string& max_images_flag) {
  const std::vector<FrameToRun> ids = ListFrames(dataset, split, max_images);
  std::vector<TrainingInstance> instances;
  ProgressBar progress(static_cast<int64_t>(ids.size()), label, "img");
  for (const FrameToRun& id : ids) {
    const int scene = id.scene_id, image = id.im_id;
    progress.Advance();
    auto stored = std::make_shared<TrainingFrame>();
    stored->frame = dataset.LoadFrame(split, scene, image);
    bool predicted = false;
    std::set<int> seen;
    for (const GroundTruthInstance& gt : stored->frame.gt) {
      const auto object = objects.find(gt.obj_id);
      if (object == objects.end() || !seen.insert(gt.obj_id).second) continue;
      if (!predicted) {
        stored->prediction =
            forest.Predict(stored->frame.rgb, stored->frame.depth_mm);
        // Only the set's objects in this frame are kept (before any
        // observation points into the list).
        std::vector<ObjectPrediction>& predicted_objects =
            stored->prediction.objects;
        predicted_objects.erase(
            std::remove_if(predicted_objects.begin(), predicted_objects.end(),
                           [&](const ObjectPrediction& p) {
                             return !FrameShows(stored->frame, objects,
                                                p.obj_id);
                           }),
            predicted_objects.end());
        if (instances.empty()) {
          CheckPredictionsFit(dataset.root() + "/" + split, ids.size(),
                              stored->prediction.ImageBytes(), max_images_flag,
                              PhysicalMemoryBytes());
        }
        predicted = true;
      }
      TrainingInstance& instance = instances.emplace_back();
      instance.frame = stored;
      instance.object = &object->second;
      instance.truth = gt.pose;
      instance.observation = {&stored->frame.camera, &stored->frame.depth_mm,
                              &stored->prediction.ForObject(gt.obj_id),
                              &object->second.model};
    }
  }
  if (instances.empty()) {
    throw Error(dataset.root() + "/" + split +
                ": no image shows any of the objects");
  }
  return instances;
}

void DropProbabilityPixels(std::vector<TrainingInstance>& instances,
                           double max_share, uint64_t seed) {
  if (!(max_share >= 0.0 && max_share <= 1.0)) {
    throw Error("the probability dropout's largest share must be in [0, 1]");
  }
  if (max_share == 0.0) return;
  for (size_t i = 0; i < instances.size(); ++i) {
    TrainingInstance& instance = instances[i];
    Rng rng = Rng(seed).Fork(i);
    const double share = rng.Uniform(0.0, max_share);
    // The Mats of the copy share the frame's pixels but the probability's.
    auto own =
        std::make_shared<ObjectPrediction>(*instance.observation.prediction);
    own->probability = own->probability.clone();
    for (int y = 0; y < own->probability.rows; ++y) {
      float* row = own->probability.ptr<float>(y);
      for (int x = 0; x < own->probability.cols; ++x) {
        if (rng.Uniform() < share) row[x] = 0.0f;
      }
    }
    instance.observation.prediction = own.get();
    instance.own_prediction = std::move(own);
  }
}

std::vector<TrainingExample> MakeTrainingExamples(
    const std::vector<TrainingInstance>& instances, CnnEnergy& energy,
    bool residual) {
  std::vector<TrainingExample> examples;
  for (const TrainingInstance& instance : instances) {
    TrainingExample& example = examples.emplace_back();
    example.ground_truth = instance.truth;
    example.pixel_tangent_steps =
        PixelScaleTangentSteps(*instance.observation.camera, instance.truth,
                               instance.observation.model->info.diameter_mm);
    example.make_input = [&energy, &instance](const std::vector<Pose>& poses) {
      return energy.MakeInput(instance.observation, poses);
    };
    example.make_shifted_input =
        [&energy, &instance](const std::vector<Pose>& poses, double shift_mm) {
          const cv::Mat depth =
              ShiftedDepth(*instance.observation.depth_mm, shift_mm);
          Observation shifted = instance.observation;
          shifted.depth_mm = &depth;
          return energy.MakeInput(shifted, poses);
        };
    if (residual) {
      example.fixed_energy = [&energy,
                              &instance](const std::vector<Pose>& poses) {
        return energy.BrachmannTerm(instance.observation, poses);
      };
    }
  }
  return examples;
}

}  // namespace posesynth

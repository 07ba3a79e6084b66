#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "posesynth/core/pose.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/energy/energy.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/train/maximum_likelihood_trainer.h"
#include "posesynth/train/training_object.h"

namespace posesynth {

// A frame and its forest prediction, shared by the training instances in
// it. The prediction holds the objects of the training set shown in the
// frame only.
struct TrainingFrame {
  Frame frame;
  ForestPrediction prediction;
};

// One labelled training image (x_i, H_i) of Krull et al. 2015, Sec. 3.4:
// the first annotated instance of an object in a frame, its ground truth
// and its observation (pointing into the shared frame and the object).
struct TrainingInstance {
  std::shared_ptr<const TrainingFrame> frame;
  const TrainingObject* object = nullptr;
  Pose truth;
  Observation observation;
  // The instance's own copy of its object's prediction where training
  // changes it (DropProbabilityPixels); null: the frame's.
  std::shared_ptr<const ObjectPrediction> own_prediction;
};

// The instances of `objects` in the first max_images images of the split
// (0: every image), in frame order and each frame's scene_gt order, with
// their forest predictions (the forest runs once per frame that shows one
// of the objects). After the first prediction, refuses a split whose
// predictions would not fit in memory (CheckPredictionsFit, naming
// --<max_images_flag>). `label` names the progress bar on stderr. Throws
// posesynth::Error naming the split when no image shows any of the objects.
// The instances point into `objects`, which the caller keeps alive.
std::vector<TrainingInstance> LoadTrainingInstances(
    const BopDataset& dataset, const std::string& split, int max_images,
    const std::map<int, TrainingObject>& objects, const Forest& forest,
    const std::string& label, const std::string& max_images_flag);

// posesynth's probability dropout (not in the paper): for each instance a
// share u ~ U(0, max_share) of its pixels, each with probability u, gets the
// object's combined probability p(c | q) = 0 (the CNN energy's channel 4 at
// -1 there), drawn once from Rng(seed).Fork(index), the same in every step.
// The trees' own probabilities, which choose the coordinates, are kept. So
// the network also learns from truths on which the forest marks little of
// the object, as it does on the real egg box (docs/cnn_energy_probe.md,
// "The real egg box"). The frames' predictions are left as they are; each
// changed instance points at its own copy. max_share 0 changes nothing.
// Throws posesynth::Error for max_share outside [0, 1].
void DropProbabilityPixels(std::vector<TrainingInstance>& instances,
                           double max_share, uint64_t seed);

// The trainer's view of each instance: its ground truth and the network
// inputs of poses on it (energy.MakeInput); with residual, the fixed part
// alpha E_B of posesynth's residual energy (energy.BrachmannTerm) too. The
// examples refer to `instances` and `energy`, which the caller keeps alive.
std::vector<TrainingExample> MakeTrainingExamples(
    const std::vector<TrainingInstance>& instances, CnnEnergy& energy,
    bool residual);

}  // namespace posesynth

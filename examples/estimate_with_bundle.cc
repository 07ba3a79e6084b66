// Estimating the 6D pose of every object of one RGB-D frame with a model
// bundle (posesynth_train_models, or the shipped models/lmo): the bundle
// holds the forest, the object models and the estimator's and energy's
// settings, so a program needs nothing else. Each estimate is compared with
// the frame's ground truth by ADD.
//
//   estimate_with_bundle BUNDLE DATASET_ROOT [SPLIT SCENE_ID IM_ID]
//
// DATASET_ROOT is a dataset in the BOP layout (its models are not needed);
// the frame is the first image of the first scene of the split "test"
// unless given; every annotated object in it that the bundle knows is
// estimated.

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string>

#include "posesynth/bundle/model_bundle.h"
#include "posesynth/core/rng.h"
#include "posesynth/energy/energy_factory.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/render_allocator.h"

namespace posesynth {
namespace {

int Run(int argc, char** argv) {
  // The bundle: its files, models and settings, checked as it loads.
  const ModelBundle bundle = ModelBundle::Load(argv[1]);
  const BopDataset models(bundle.ModelsRoot());
  const Forest forest = Forest::Load(bundle.ForestPath());
  const std::unique_ptr<Energy> energy =
      MakeEnergy(bundle.EnergyName(), bundle.EnergyConfig());
  PoseEstimator estimator(bundle.EstimatorConfig(), *energy);

  const BopDataset dataset(argv[2]);
  const std::string split = argc == 6 ? argv[3] : "test";
  const int scene_id =
      argc == 6 ? std::stoi(argv[4]) : dataset.SceneIds(split).front();
  const int im_id = argc == 6 ? std::stoi(argv[5])
                              : dataset.ImageIds(split, scene_id).front();
  const Frame frame = dataset.LoadFrame(split, scene_id, im_id);
  const ForestPrediction prediction = forest.Predict(frame.rgb, frame.depth_mm);
  std::printf("bundle %s: energy %s, %zu objects\n", bundle.root().c_str(),
              bundle.EnergyName().c_str(), bundle.ObjectIds().size());

  Rng rng(1);
  const std::vector<int> known = bundle.ObjectIds();
  for (const GroundTruthInstance& truth : frame.gt) {
    if (std::find(known.begin(), known.end(), truth.obj_id) == known.end()) {
      continue;
    }
    const ObjectModel model = models.LoadModel(truth.obj_id);
    Observation observation;
    observation.camera = &frame.camera;
    observation.depth_mm = &frame.depth_mm;
    observation.prediction = &prediction.ForObject(truth.obj_id);
    observation.model = &model;
    const Pose pose = estimator.Estimate(observation, rng).estimate.pose;

    const PoseErrors errors(models.LoadEvalModel(truth.obj_id));
    const double error_mm = errors.CriterionErrorMm(pose, truth.pose);
    const Eigen::Vector3d& t = pose.translation_mm();
    std::printf(
        "object %d: t = %.1f %.1f %.1f mm, %s %.1f mm (%.1f%% of "
        "the diameter)\n",
        truth.obj_id, t.x(), t.y(), t.z(), errors.uses_adds() ? "ADD-S" : "ADD",
        error_mm, 100.0 * error_mm / errors.diameter_mm());
  }
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  if (argc != 3 && argc != 6) {
    std::fprintf(stderr,
                 "usage: %s BUNDLE DATASET_ROOT [SPLIT SCENE_ID IM_ID]\n",
                 argv[0]);
    return 2;
  }
  try {
    // The energy renders every pose it scores.
    posesynth::ConfigureAllocatorForRendering();
    return posesynth::Run(argc, argv);
  } catch (const std::exception& error) {  // posesynth::Error names the file
    std::fprintf(stderr, "%s: %s\n", argv[0], error.what());
    return 1;
  }
}

// Estimating the 6D pose of the objects in one RGB-D frame with posesynth's
// library API: the forest of Brachmann et al. 2014 predicts, for every pixel,
// each object's probability and 3D object coordinates; RANSAC hypotheses
// from them are scored by Brachmann's energy and the best refined
// (PoseEstimator); the estimate is compared with the frame's ground truth by
// ADD, the mean distance of the model's points in the two poses.
//
//   estimate_one_frame DATASET_ROOT FOREST_FILE [SPLIT SCENE_ID IM_ID]
//
// DATASET_ROOT is a dataset in the BOP layout (models/ and the split's
// scenes), FOREST_FILE a forest of posesynth_train_forest. The frame is the
// first image of the first scene of the split "test" unless given; every
// annotated object in it that the forest knows is estimated.

#include <cstdio>
#include <exception>
#include <string>

#include "posesynth/core/rng.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/render_allocator.h"

namespace posesynth {
namespace {

int Run(int argc, char** argv) {
  // The frame: colour, depth in mm, camera and ground-truth poses.
  const BopDataset dataset(argv[1]);
  const std::string split = argc == 6 ? argv[3] : "test";
  const int scene_id =
      argc == 6 ? std::stoi(argv[4]) : dataset.SceneIds(split).front();
  const int im_id = argc == 6 ? std::stoi(argv[5])
                              : dataset.ImageIds(split, scene_id).front();
  const Frame frame = dataset.LoadFrame(split, scene_id, im_id);

  // The forest's prediction for every pixel, one per object it knows.
  const Forest forest = Forest::Load(argv[2]);
  const ForestPrediction prediction = forest.Predict(frame.rgb, frame.depth_mm);

  // Brachmann's energy and the estimator at their defaults: 210 hypotheses,
  // the 25 of lowest energy refined on their inliers.
  BrachmannEnergy energy{BrachmannEnergyConfig()};
  PoseEstimator estimator(PoseEstimatorConfig(), energy);
  Rng rng(1);

  for (const GroundTruthInstance& truth : frame.gt) {
    bool known = false;
    for (const ForestObject& object : forest.objects())
      known |= object.obj_id == truth.obj_id;
    if (!known) continue;

    const ObjectModel model = dataset.LoadModel(truth.obj_id);
    Observation observation;
    observation.camera = &frame.camera;
    observation.depth_mm = &frame.depth_mm;
    observation.prediction = &prediction.ForObject(truth.obj_id);
    observation.model = &model;
    const Pose pose = estimator.Estimate(observation, rng).estimate.pose;

    const PoseErrors errors(dataset.LoadEvalModel(truth.obj_id));
    const double add_mm = errors.AddMm(pose, truth.pose);
    std::printf("scene %d image %d, object %d\n", scene_id, im_id,
                truth.obj_id);
    // The pose maps model points (mm) to the camera: x = R X + t.
    const Eigen::Matrix3d& r = pose.rotation();
    std::printf("  R = %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n", r(0, 0),
                r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1),
                r(2, 2));
    const Eigen::Vector3d& t = pose.translation_mm();
    std::printf("  t = %.3f %.3f %.3f mm\n", t.x(), t.y(), t.z());
    std::printf("  ADD to the ground truth: %.2f mm (%.1f%% of the diameter)\n",
                add_mm, 100.0 * add_mm / errors.diameter_mm());
  }
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  if (argc != 3 && argc != 6) {
    std::fprintf(stderr,
                 "usage: %s DATASET_ROOT FOREST_FILE [SPLIT SCENE_ID IM_ID]\n",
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

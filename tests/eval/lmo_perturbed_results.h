#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "posesynth/core/error.h"
#include "posesynth/io/bop_results.h"
#include "posesynth/io/bop_scene.h"
#include "posesynth/io/models_info.h"

namespace posesynth {

// The bundled real LM-O frames (test scene 2, images 8, 499 and 1071) and
// pose estimates made from their ground truth with known errors, for objects
// 1 (diameter 102.099 mm), 5 (201.404), 6 (154.546) and 10 (the egg box,
// 164.628, symmetric).
inline const std::string kLmoRoot = POSESYNTH_SOURCE_DIR "/data/lmo";
inline const std::vector<int> kPerturbedObjects = {1, 5, 6, 10};

inline Pose LmoTruth(int im_id, int obj_id) {
  const SceneGroundTruth gt =
      ReadSceneGroundTruth(kLmoRoot + "/test/000002/scene_gt.json");
  for (const GroundTruthInstance& instance : gt.at(im_id)) {
    if (instance.obj_id == obj_id) return instance.pose;
  }
  throw Error("no obj " + std::to_string(obj_id) + " in image " +
              std::to_string(im_id));
}

inline Pose CameraShift(double x, double y, double z) {
  return Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, z));
}

inline PoseEstimate LmoEstimate(int scene_id, int im_id, int obj_id,
                                double score, const Pose& pose) {
  PoseEstimate estimate;
  estimate.scene_id = scene_id;
  estimate.im_id = im_id;
  estimate.obj_id = obj_id;
  estimate.score = score;
  estimate.pose = pose;
  estimate.time_s = 1.5;
  return estimate;
}

// Instances of objects 1, 5, 6, 10 (by image, gt_index 0, 1, 2, 5):
//   image 8:    obj 1 shifted (3, 4, 0) mm: ADD 5 mm, correct (plus a
//               lower-scored estimate 300 mm off, left unmatched);
//               obj 5 shifted 0.2 diameter: wrong; obj 6 missing;
//               obj 10 = truth * its symmetry: correct by ADD-S.
//   image 499:  obj 1, obj 5 exact; obj 6 rotated 60 deg about its z axis:
//               wrong; obj 10 missing.
//   image 1071: obj 1 missing; obj 5 shifted 0.099 diameter: correct;
//               obj 6 shifted 0.101 diameter: wrong; obj 10 exact.
// Outside the evaluation: one estimate for scene 3, one for obj 8.
inline std::vector<PoseEstimate> PerturbedLmoEstimates() {
  const ModelsInfo models_info =
      ReadModelsInfo(kLmoRoot + "/models/models_info.json");
  const Pose eggbox_symmetry = models_info.at(10).symmetries_discrete.at(0);
  const Pose rotation_60(
      Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
      Eigen::Vector3d::Zero());
  return {
      LmoEstimate(2, 8, 1, 0.9, CameraShift(3, 4, 0) * LmoTruth(8, 1)),
      LmoEstimate(2, 8, 1, 0.1, CameraShift(0, 0, 300) * LmoTruth(8, 1)),
      LmoEstimate(2, 8, 5, 0.8,
                  CameraShift(0.2 * 201.404, 0, 0) * LmoTruth(8, 5)),
      LmoEstimate(2, 8, 10, 0.7, LmoTruth(8, 10) * eggbox_symmetry),
      LmoEstimate(2, 499, 1, 0.9, LmoTruth(499, 1)),
      LmoEstimate(2, 499, 5, 0.9, LmoTruth(499, 5)),
      LmoEstimate(2, 499, 6, 0.9, LmoTruth(499, 6) * rotation_60),
      LmoEstimate(2, 1071, 5, 0.5,
                  CameraShift(0, 0, 0.099 * 201.404) * LmoTruth(1071, 5)),
      LmoEstimate(2, 1071, 6, 0.5,
                  CameraShift(0, 0, 0.101 * 154.546) * LmoTruth(1071, 6)),
      LmoEstimate(2, 1071, 10, 0.5, LmoTruth(1071, 10)),
      LmoEstimate(3, 8, 1, 0.9, LmoTruth(8, 1)),
      LmoEstimate(2, 8, 8, 0.9, LmoTruth(8, 8)),
  };
}

}  // namespace posesynth

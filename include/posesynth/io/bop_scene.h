#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "posesynth/core/pose.h"

namespace posesynth {

// The per-scene JSON files of the BOP format
// (https://github.com/thodan/bop_toolkit/blob/master/docs/bop_datasets_format.md).
// Every reader throws posesynth::Error naming the file, the image id and the
// key at fault: a missing key, an array of the wrong length, a value that is
// not a number, a rotation with NaNs. Instances are numbered from 0 in
// messages, as gt_index in BOP's mask file names. A cam_R_m2c is accepted
// when |R^T R - I| <= 1e-2 (LM-O's annotations deviate by up to 2e-3) and
// replaced by the nearest rotation.

// scene_gt.json: for each image id, the annotated object instances.
struct GroundTruthInstance {
  int obj_id = 0;
  Pose pose;  // cam_R_m2c, cam_t_m2c
};
using SceneGroundTruth = std::map<int, std::vector<GroundTruthInstance>>;

// scene_camera.json: for each image id, intrinsics and depth scale.
struct CameraRecord {
  std::array<double, 9> cam_K = {};
  double depth_scale = 1.0;  // stored depth * depth_scale = depth in mm
};
using SceneCameras = std::map<int, CameraRecord>;

// scene_gt_info.json: for each image id, one record per instance of
// scene_gt.json, in the same order. Boxes are [x, y, width, height] in px.
struct InstanceInfo {
  std::array<int, 4> bbox_obj = {-1, -1, -1, -1};
  std::array<int, 4> bbox_visib = {-1, -1, -1, -1};
  int px_count_all = 0;
  int px_count_valid = 0;
  int px_count_visib = 0;
  double visib_fract = 0.0;
};
using SceneGroundTruthInfo = std::map<int, std::vector<InstanceInfo>>;

SceneGroundTruth ReadSceneGroundTruth(const std::string& path);
void WriteSceneGroundTruth(const std::string& path, const SceneGroundTruth& gt);
SceneCameras ReadSceneCameras(const std::string& path);
void WriteSceneCameras(const std::string& path, const SceneCameras& cameras);
SceneGroundTruthInfo ReadSceneGroundTruthInfo(const std::string& path);
void WriteSceneGroundTruthInfo(const std::string& path,
                               const SceneGroundTruthInfo& info);

}  // namespace posesynth

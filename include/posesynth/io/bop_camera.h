#pragma once

#include <string>

#include "posesynth/core/camera.h"

namespace posesynth {

// <root>/camera.json of a BOP dataset: the intrinsics and image size that
// its images share, and their depth scale (stored depth * depth_scale = depth
// in mm):
//   {"cx": ..., "cy": ..., "fx": ..., "fy": ..., "width": ..., "height": ...,
//    "depth_scale": ...}
// Per-image intrinsics live in each scene's scene_camera.json (bop_scene.h).
struct DatasetCamera {
  Camera camera;
  double depth_scale = 1.0;
};

// Throws posesynth::Error naming the file and, where one is at fault, the key
// (missing, not a number); non-positive focal lengths or size are refused.
DatasetCamera ReadCameraJson(const std::string& path);
// Written whole or not at all (core/atomic_file.h).
void WriteCameraJson(const std::string& path, const Camera& camera,
                     double depth_scale);

}  // namespace posesynth

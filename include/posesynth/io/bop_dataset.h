#pragma once

#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/io/bop_scene.h"
#include "posesynth/io/mesh.h"
#include "posesynth/io/models_info.h"
#include "posesynth/io/object_model.h"

namespace posesynth {

// One image of a BOP scene with what is known about it. depth_mm is empty
// when the dataset has no depth images (e.g. RGB-only frames), rgb when it
// has no colour images; gt_info is empty when scene_gt_info.json is absent.
struct Frame {
  int scene_id = 0;
  int im_id = 0;
  Camera camera;
  double depth_scale = 1.0;
  cv::Mat rgb;       // CV_8UC3 BGR
  cv::Mat depth_mm;  // CV_32FC1
  std::vector<GroundTruthInstance> gt;
  std::vector<InstanceInfo> gt_info;  // same order as gt
};

// A dataset in the BOP layout:
//   <root>/models/obj_<obj_id:06d>.ply, <root>/models/models_info.json
//   <root>/models_eval/...            (optional; preferred for metrics)
//   <root>/<split>/<scene_id:06d>/scene_gt.json, scene_camera.json,
//       scene_gt_info.json, rgb/<im_id:06d>.png, depth/<im_id:06d>.png,
//       mask/<im_id:06d>_<gt_index:06d>.png, mask_visib/...
// The image size comes from the rgb or depth image (they must agree) or,
// without images, from <root>/camera.json ("width", "height").
// scene_camera.json is required; scene_gt.json and scene_gt_info.json are
// optional (test splits without annotations), but when present they must
// list every image of scene_camera.json. Colour images are rgb/*.png or, as
// in BOP's PBR training sets, rgb/*.jpg. All methods are thread-safe.
class BopDataset {
 public:
  // Throws posesynth::Error if root does not exist.
  explicit BopDataset(std::string root);

  const std::string& root() const { return root_; }
  std::string ScenePath(const std::string& split, int scene_id) const;
  // <scene>/mask_visib/<im_id>_<gt_index>.png: the visible mask of the
  // gt_index-th instance of scene_gt.json's entry for im_id.
  std::string MaskVisibPath(const std::string& split, int scene_id, int im_id,
                            int gt_index) const;
  // The mask of MaskVisibPath, which must be image_size (the frame's);
  // throws posesynth::Error naming the file otherwise.
  cv::Mat LoadMaskVisib(const std::string& split, int scene_id, int im_id,
                        int gt_index, const cv::Size& image_size) const;
  std::string ModelPath(int obj_id) const;      // models/obj_XXXXXX.ply
  std::string EvalModelPath(int obj_id) const;  // models_eval/ if present

  // Sorted; throws posesynth::Error when the split directory is missing or
  // holds no scene, which no program can use.
  std::vector<int> SceneIds(const std::string& split) const;
  std::vector<int> ImageIds(const std::string& split, int scene_id) const;

  // Reads the scene's JSON files (cached) and the frame's images. Throws
  // posesynth::Error naming the file at fault, and when the depth image's
  // size differs from the colour image's. Image ids are those of
  // scene_camera.json.
  Frame LoadFrame(const std::string& split, int scene_id, int im_id) const;

  const ModelsInfo& models_info() const;  // models/models_info.json (cached)
  // The mesh (read on every call) and the models_info.json entry of obj_id;
  // throws when either is missing.
  ObjectModel LoadModel(int obj_id) const;      // models/ mesh
  ObjectModel LoadEvalModel(int obj_id) const;  // models_eval/ or models/

 private:
  struct SceneFiles {
    SceneGroundTruth gt;
    SceneCameras cameras;
    SceneGroundTruthInfo gt_info;
    bool has_gt = false;       // scene_gt.json present
    bool has_gt_info = false;  // scene_gt_info.json present
  };
  const SceneFiles& Scene(const std::string& split, int scene_id) const;
  ObjectModel ReadObjectModel(int obj_id, const std::string& mesh_path) const;

  // Scene files and models_info, read once on first use. Guarded by a mutex,
  // so that frames may be loaded from several threads; shared by copies.
  struct Cache;
  std::string root_;
  std::shared_ptr<Cache> cache_;
};

}  // namespace posesynth

#include "posesynth/io/bop_dataset.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "json_fields.h"
#include "posesynth/core/error.h"
#include "posesynth/io/image_io.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;
namespace jf = json_fields;

std::string Id6(int id) {
  char text[32];
  std::snprintf(text, sizeof(text), "%06d", id);
  return text;
}

// A scene folder's name: up to 9 digits.
bool IsNumber(const std::string& name) {
  return !name.empty() && name.size() <= 9 &&
         std::all_of(name.begin(), name.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

std::string SizeText(const cv::Mat& image) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows);
}

}  // namespace

struct BopDataset::Cache {
  std::mutex mutex;
  // std::map never moves its elements, so references handed out stay valid
  // while other threads insert.
  std::map<std::string, SceneFiles> scenes;
  std::unique_ptr<ModelsInfo> models_info;
};

BopDataset::BopDataset(std::string root)
    : root_(std::move(root)), cache_(std::make_shared<Cache>()) {
  while (root_.size() > 1 && root_.back() == '/') root_.pop_back();
  if (!fs::is_directory(root_)) {
    throw Error(root_ + ": BOP dataset root is not a directory");
  }
}

std::string BopDataset::ScenePath(const std::string& split,
                                  int scene_id) const {
  return root_ + "/" + split + "/" + Id6(scene_id);
}

std::string BopDataset::MaskVisibPath(const std::string& split, int scene_id,
                                      int im_id, int gt_index) const {
  return ScenePath(split, scene_id) + "/mask_visib/" + Id6(im_id) + "_" +
         Id6(gt_index) + ".png";
}

cv::Mat BopDataset::LoadMaskVisib(const std::string& split, int scene_id,
                                  int im_id, int gt_index,
                                  const cv::Size& image_size) const {
  const std::string path = MaskVisibPath(split, scene_id, im_id, gt_index);
  const cv::Mat mask = ReadMaskImage(path);
  if (mask.size() != image_size) {
    throw Error(path + " is " + SizeText(mask) + " but the image is " +
                std::to_string(image_size.width) + "x" +
                std::to_string(image_size.height));
  }
  return mask;
}

std::string BopDataset::ModelPath(int obj_id) const {
  return root_ + "/models/obj_" + Id6(obj_id) + ".ply";
}

std::string BopDataset::EvalModelPath(int obj_id) const {
  const std::string path = root_ + "/models_eval/obj_" + Id6(obj_id) + ".ply";
  return fs::is_regular_file(path) ? path : ModelPath(obj_id);
}

std::vector<int> BopDataset::SceneIds(const std::string& split) const {
  const std::string dir = root_ + "/" + split;
  if (!fs::is_directory(dir)) {
    throw Error(dir + ": split directory missing");
  }
  std::vector<int> ids;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && IsNumber(name)) ids.push_back(std::stoi(name));
  }
  if (ids.empty()) {
    throw Error(dir +
                ": split directory holds no scene (no <scene_id>/ "
                "directory)");
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<int> BopDataset::ImageIds(const std::string& split,
                                      int scene_id) const {
  std::vector<int> ids;
  for (const auto& [im_id, record] : Scene(split, scene_id).cameras) {
    ids.push_back(im_id);
  }
  return ids;
}

const BopDataset::SceneFiles& BopDataset::Scene(const std::string& split,
                                                int scene_id) const {
  const std::string dir = ScenePath(split, scene_id);
  std::lock_guard<std::mutex> lock(cache_->mutex);
  const auto it = cache_->scenes.find(dir);
  if (it != cache_->scenes.end()) return it->second;

  if (!fs::is_directory(dir)) throw Error(dir + ": scene directory missing");
  SceneFiles files;
  const std::string camera_path = dir + "/scene_camera.json";
  const std::string gt_path = dir + "/scene_gt.json";
  const std::string gt_info_path = dir + "/scene_gt_info.json";
  files.cameras = ReadSceneCameras(camera_path);
  files.has_gt = fs::exists(gt_path);
  if (files.has_gt) files.gt = ReadSceneGroundTruth(gt_path);
  files.has_gt_info = fs::exists(gt_info_path);
  if (files.has_gt_info) files.gt_info = ReadSceneGroundTruthInfo(gt_info_path);
  for (const auto& [im_id, record] : files.cameras) {
    if (files.has_gt && files.gt.count(im_id) == 0) {
      throw Error(gt_path + ": image " + std::to_string(im_id) + " of " +
                  camera_path + " missing");
    }
    if (files.has_gt_info) {
      const auto info = files.gt_info.find(im_id);
      if (info == files.gt_info.end()) {
        throw Error(gt_info_path + ": image " + std::to_string(im_id) + " of " +
                    camera_path + " missing");
      }
      const size_t num_gt = files.has_gt ? files.gt.at(im_id).size() : 0;
      if (files.has_gt && info->second.size() != num_gt) {
        throw Error(gt_info_path + ": image " + std::to_string(im_id) +
                    " has " + std::to_string(info->second.size()) +
                    " instances, " + gt_path + " has " +
                    std::to_string(num_gt));
      }
    }
  }
  return cache_->scenes.emplace(dir, std::move(files)).first->second;
}

Frame BopDataset::LoadFrame(const std::string& split, int scene_id,
                            int im_id) const {
  const SceneFiles& files = Scene(split, scene_id);
  const std::string dir = ScenePath(split, scene_id);
  const auto camera = files.cameras.find(im_id);
  if (camera == files.cameras.end()) {
    throw Error(dir + "/scene_camera.json: image " + std::to_string(im_id) +
                " missing");
  }
  Frame frame;
  frame.scene_id = scene_id;
  frame.im_id = im_id;
  frame.depth_scale = camera->second.depth_scale;
  if (files.has_gt) frame.gt = files.gt.at(im_id);
  if (files.has_gt_info) frame.gt_info = files.gt_info.at(im_id);

  std::string rgb_path = dir + "/rgb/" + Id6(im_id) + ".png";
  if (!fs::exists(rgb_path) &&
      fs::exists(dir + "/rgb/" + Id6(im_id) + ".jpg")) {
    rgb_path = dir + "/rgb/" + Id6(im_id) + ".jpg";
  }
  const std::string depth_path = dir + "/depth/" + Id6(im_id) + ".png";
  if (fs::exists(rgb_path)) frame.rgb = ReadColorImage(rgb_path);
  if (fs::exists(depth_path)) {
    frame.depth_mm = ReadDepthImageMm(depth_path, frame.depth_scale);
  }
  if (!frame.rgb.empty() && !frame.depth_mm.empty() &&
      frame.rgb.size() != frame.depth_mm.size()) {
    throw Error(rgb_path + " is " + SizeText(frame.rgb) + " but " + depth_path +
                " is " + SizeText(frame.depth_mm));
  }

  int width = 0, height = 0;
  if (!frame.rgb.empty() || !frame.depth_mm.empty()) {
    const cv::Mat& image = frame.rgb.empty() ? frame.depth_mm : frame.rgb;
    width = image.cols;
    height = image.rows;
  } else {
    const std::string camera_json = root_ + "/camera.json";
    if (!fs::exists(camera_json)) {
      throw Error(dir + ": image " + std::to_string(im_id) +
                  " has neither rgb nor depth image, and " + camera_json +
                  " (which would give the image size) is missing");
    }
    const nlohmann::json json = jf::ReadObject(camera_json);
    width = jf::Integer(jf::Field(json, "width", camera_json), "width",
                        camera_json);
    height = jf::Integer(jf::Field(json, "height", camera_json), "height",
                         camera_json);
  }
  try {
    frame.camera = Camera::FromBop(camera->second.cam_K, width, height);
  } catch (const Error& e) {
    throw Error(dir + "/scene_camera.json: image " + std::to_string(im_id) +
                ": " + e.what());
  }
  return frame;
}

const ModelsInfo& BopDataset::models_info() const {
  std::lock_guard<std::mutex> lock(cache_->mutex);
  if (!cache_->models_info) {
    cache_->models_info = std::make_unique<ModelsInfo>(
        ReadModelsInfo(root_ + "/models/models_info.json"));
  }
  return *cache_->models_info;
}

ObjectModel BopDataset::LoadModel(int obj_id) const {
  return ReadObjectModel(obj_id, ModelPath(obj_id));
}

ObjectModel BopDataset::LoadEvalModel(int obj_id) const {
  return ReadObjectModel(obj_id, EvalModelPath(obj_id));
}

ObjectModel BopDataset::ReadObjectModel(int obj_id,
                                        const std::string& mesh_path) const {
  const ModelsInfo& infos = models_info();
  const auto info = infos.find(obj_id);
  if (info == infos.end()) {
    throw Error(root_ + "/models/models_info.json: object " +
                std::to_string(obj_id) + " missing");
  }
  ObjectModel model;
  model.obj_id = obj_id;
  model.mesh = ReadMesh(mesh_path);
  model.info = info->second;
  return model;
}

}  // namespace posesynth

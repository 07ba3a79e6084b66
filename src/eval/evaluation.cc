#include "posesynth/eval/evaluation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <tuple>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/io/bop_scene.h"

namespace posesynth {
namespace {

using ImageObjectKey = std::tuple<int, int, int>;  // scene_id, im_id, obj_id

bool Contains(const std::vector<int>& values, int value) {
  return std::find(values.begin(), values.end(), value) != values.end();
}

// The ground truth of one scene: scene_gt.json, scene_camera.json and, when
// present, scene_gt_info.json (checked to list as many instances).
struct SceneTruth {
  int scene_id = 0;
  std::string directory;
  SceneGroundTruth gt;
  SceneCameras cameras;
  SceneGroundTruthInfo gt_info;
  bool has_gt_info = false;
};

SceneTruth ReadSceneTruth(const BopDataset& dataset, const std::string& split,
                          int scene_id) {
  SceneTruth scene;
  scene.scene_id = scene_id;
  scene.directory = dataset.ScenePath(split, scene_id);
  scene.gt = ReadSceneGroundTruth(scene.directory + "/scene_gt.json");
  scene.cameras = ReadSceneCameras(scene.directory + "/scene_camera.json");
  const std::string info_path = scene.directory + "/scene_gt_info.json";
  scene.has_gt_info = std::filesystem::exists(info_path);
  if (scene.has_gt_info) {
    scene.gt_info = ReadSceneGroundTruthInfo(info_path);
  }
  for (const auto& [im_id, instances] : scene.gt) {
    if (scene.cameras.count(im_id) == 0) {
      throw Error(scene.directory + "/scene_camera.json: image " +
                  std::to_string(im_id) + " of scene_gt.json has no camera");
    }
    if (!scene.has_gt_info) continue;
    const auto info = scene.gt_info.find(im_id);
    if (info == scene.gt_info.end() ||
        info->second.size() != instances.size()) {
      throw Error(info_path + ": image " + std::to_string(im_id) +
                  " must list " + std::to_string(instances.size()) +
                  " instances as scene_gt.json does");
    }
  }
  return scene;
}

std::string FormatValue(double value) {
  if (std::isnan(value)) return "nan";
  std::ostringstream out;
  out.precision(9);
  out << value;
  return out.str();
}

}  // namespace

const char kInstanceEvaluationsCsvHeader[] =
    "scene_id,im_id,obj_id,gt_index,score,add_mm,adds_mm,mssd_mm,mspd_px,"
    "rotation_error_deg,translation_error_mm,visib_fract,correct";

Evaluation EvaluatePoseEstimates(const BopDataset& dataset,
                                 const std::vector<PoseEstimate>& estimates,
                                 const EvaluationOptions& options) {
  const std::vector<int> split_scene_ids = dataset.SceneIds(options.split);
  std::vector<int> scene_ids = options.scene_ids;
  if (scene_ids.empty()) scene_ids = split_scene_ids;
  for (int scene_id : scene_ids) {
    if (!Contains(split_scene_ids, scene_id)) {
      throw Error(dataset.root() + "/" + options.split + ": no scene " +
                  std::to_string(scene_id));
    }
  }
  std::sort(scene_ids.begin(), scene_ids.end());
  for (int obj_id : options.obj_ids) {
    if (dataset.models_info().count(obj_id) == 0) {
      throw Error(dataset.root() + "/models/models_info.json: no object " +
                  std::to_string(obj_id));
    }
  }

  std::vector<SceneTruth> scenes;
  int num_images = 0;
  for (int scene_id : scene_ids) {
    scenes.push_back(ReadSceneTruth(dataset, options.split, scene_id));
    SceneGroundTruth& gt = scenes.back().gt;
    for (auto image = gt.begin(); image != gt.end();) {
      const bool chosen = options.images.empty() ||
                          options.images.count({scene_id, image->first}) != 0;
      image = chosen ? std::next(image) : gt.erase(image);
    }
    num_images += static_cast<int>(gt.size());
  }
  const auto evaluated = [&options](int obj_id) {
    return options.obj_ids.empty() || Contains(options.obj_ids, obj_id);
  };

  // The estimates by image and object; the rest are outside the evaluation.
  Evaluation evaluation;
  evaluation.correct_fraction_of_diameter =
      options.correct_fraction_of_diameter;
  std::map<ImageObjectKey, std::vector<PoseEstimate>> estimates_by_key;
  std::set<ImageObjectKey> evaluated_keys;
  for (const SceneTruth& scene : scenes) {
    for (const auto& [im_id, instances] : scene.gt) {
      for (const GroundTruthInstance& instance : instances) {
        if (evaluated(instance.obj_id)) {
          evaluated_keys.insert({scene.scene_id, im_id, instance.obj_id});
        }
      }
    }
  }
  // Nothing to evaluate gives no accuracy at all, not a table of zeros.
  if (evaluated_keys.empty()) {
    std::string objects;
    for (int obj_id : options.obj_ids) {
      objects +=
          (objects.empty() ? " of objects " : ",") + std::to_string(obj_id);
    }
    throw Error(dataset.root() + "/" + options.split +
                ": no ground-truth instance" + objects + " to evaluate");
  }
  std::set<std::pair<int, int>> evaluated_images;
  for (const SceneTruth& scene : scenes) {
    for (const auto& image : scene.gt) {
      evaluated_images.insert({scene.scene_id, image.first});
    }
  }
  for (const PoseEstimate& estimate : estimates) {
    const ImageObjectKey key{estimate.scene_id, estimate.im_id,
                             estimate.obj_id};
    if (evaluated_keys.count(key) != 0) {
      estimates_by_key[key].push_back(estimate);
    } else if (evaluated_images.count({estimate.scene_id, estimate.im_id}) !=
                   0 &&
               evaluated(estimate.obj_id)) {
      ++evaluation.num_unmatched_estimates;  // object not in the image
    } else {
      ++evaluation.num_ignored_estimates;
    }
  }

  std::map<int, std::unique_ptr<PoseErrors>> errors_by_object;
  const auto errors_of = [&](int obj_id) -> const PoseErrors& {
    auto& errors = errors_by_object[obj_id];
    if (!errors) {
      errors = std::make_unique<PoseErrors>(dataset.LoadEvalModel(obj_id));
    }
    return *errors;
  };

  std::unique_ptr<ProgressBar> progress;
  if (options.show_progress) {
    progress = std::make_unique<ProgressBar>(num_images, "evaluating", "img");
  }
  for (const SceneTruth& scene : scenes) {
    // The image size, which the camera needs, from one frame of the scene.
    int width = 0, height = 0;
    if (!scene.gt.empty()) {
      const Frame frame = dataset.LoadFrame(options.split, scene.scene_id,
                                            scene.gt.begin()->first);
      width = frame.camera.width();
      height = frame.camera.height();
    }
    for (const auto& [im_id, instances] : scene.gt) {
      const Camera camera =
          Camera::FromBop(scene.cameras.at(im_id).cam_K, width, height);
      std::set<int> obj_ids;
      for (const GroundTruthInstance& instance : instances) {
        if (evaluated(instance.obj_id)) obj_ids.insert(instance.obj_id);
      }
      std::vector<InstanceEvaluation> image_instances(instances.size());
      for (int obj_id : obj_ids) {
        std::vector<Pose> truths;
        std::vector<int> gt_indices;
        for (size_t g = 0; g < instances.size(); ++g) {
          if (instances[g].obj_id != obj_id) continue;
          truths.push_back(instances[g].pose);
          gt_indices.push_back(static_cast<int>(g));
        }
        const auto found =
            estimates_by_key.find({scene.scene_id, im_id, obj_id});
        const std::vector<PoseEstimate> none;
        int num_unmatched = 0;
        const std::vector<InstanceEvaluation> matched =
            MatchEstimatesToInstances(
                errors_of(obj_id), camera, truths,
                found == estimates_by_key.end() ? none : found->second,
                options.correct_fraction_of_diameter, &num_unmatched);
        evaluation.num_unmatched_estimates += num_unmatched;
        for (size_t k = 0; k < matched.size(); ++k) {
          image_instances[gt_indices[k]] = matched[k];
        }
      }
      for (size_t g = 0; g < instances.size(); ++g) {
        if (!evaluated(instances[g].obj_id)) continue;
        InstanceEvaluation instance = image_instances[g];
        instance.scene_id = scene.scene_id;
        instance.im_id = im_id;
        instance.obj_id = instances[g].obj_id;
        instance.gt_index = static_cast<int>(g);
        if (scene.has_gt_info) {
          instance.visib_fract = scene.gt_info.at(im_id)[g].visib_fract;
        }
        evaluation.instances.push_back(instance);
      }
      if (progress) progress->Advance();
    }
  }
  return evaluation;
}

void WriteInstanceEvaluationsCsv(
    const std::string& path, const std::vector<InstanceEvaluation>& instances) {
  std::ostringstream out;
  out << kInstanceEvaluationsCsvHeader << '\n';
  for (const InstanceEvaluation& i : instances) {
    out << i.scene_id << ',' << i.im_id << ',' << i.obj_id << ',' << i.gt_index
        << ',' << FormatValue(i.score) << ',' << FormatValue(i.add_mm) << ','
        << FormatValue(i.adds_mm) << ',' << FormatValue(i.mssd_mm) << ','
        << FormatValue(i.mspd_px) << ',' << FormatValue(i.rotation_error_deg)
        << ',' << FormatValue(i.translation_error_mm) << ','
        << FormatValue(i.visib_fract) << ',' << (i.correct ? 1 : 0) << '\n';
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace posesynth

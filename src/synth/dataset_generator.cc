#include "posesynth/synth/dataset_generator.h"

#include <omp.h>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "footprint_layout.h"
#include "image_plan.h"
#include "image_rendering.h"
#include "mesh_library.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/io/bop_camera.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_scene.h"
#include "posesynth/io/models_info.h"
#include "posesynth/render/renderer.h"
#include "view_planning.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;
using generation::ArrangeTable;
using generation::ImagePlan;
using generation::ImageRecord;
using generation::LoadLibrary;
using generation::MeshLibrary;
using generation::PlanTestImage;
using generation::PlanTrainImage;
using generation::RenderImage;
using generation::SceneDir;
using generation::SceneMesh;
using generation::TableScene;

constexpr uint64_t kSceneStride = 100000;  // rng streams per scene

// Copies the file from onto to whole or not at all: into to + ".partial",
// then renamed onto to.
void CopyFileAtomically(const std::string& from, const std::string& to) {
  const std::string partial = to + ".partial";
  std::error_code error;
  fs::copy_file(from, partial, fs::copy_options::overwrite_existing, error);
  if (!error) fs::rename(partial, to, error);
  if (error) {
    fs::remove(partial, error);
    throw Error(from + ": cannot be copied to " + to);
  }
}

// models/ (and models_eval/) of the targets, models_info.json, camera.json.
void WriteDatasetFiles(const GeneratorConfig& config,
                       const MeshLibrary& library,
                       const std::string& output_root) {
  const BopDataset source(config.models_root);
  std::error_code error;
  fs::create_directories(output_root + "/models", error);
  if (error) throw Error(output_root + "/models: " + error.message());
  const bool has_eval = fs::is_directory(config.models_root + "/models_eval");
  if (has_eval) fs::create_directories(output_root + "/models_eval", error);
  const BopDataset target(output_root);
  for (const auto& entry : library.target_info) {
    const std::string from = source.ModelPath(entry.first);
    const std::string to = target.ModelPath(entry.first);
    CopyFileAtomically(from, to);
    if (has_eval) {
      const std::string eval_from = source.EvalModelPath(entry.first);
      CopyFileAtomically(eval_from,
                         output_root + "/models_eval/" +
                             fs::path(eval_from).filename().string());
    }
  }
  WriteModelsInfo(output_root + "/models/models_info.json",
                  library.target_info);
  if (has_eval) {
    WriteModelsInfo(output_root + "/models_eval/models_info.json",
                    library.target_info);
  }
  WriteCameraJson(output_root + "/camera.json", config.camera,
                  config.depth_scale);
}

void CheckConfig(const GeneratorConfig& config) {
  if (config.images_per_scene < 1 ||
      config.images_per_scene >= static_cast<int>(kSceneStride) - 1) {
    throw Error("GeneratorConfig: images_per_scene must be in [1, 99998]");
  }
  if (config.num_scenes < 1)
    throw Error("GeneratorConfig: num_scenes must be >= 1");
  if (config.depth_scale <= 0)
    throw Error("GeneratorConfig: depth_scale must be > 0");
  if (config.train.min_distance_mm <= 0 ||
      config.train.max_distance_mm < config.train.min_distance_mm) {
    throw Error("GeneratorConfig: train distances must satisfy 0 < min <= max");
  }
  if (config.test.min_camera_distance_mm <= 0 ||
      config.test.max_camera_distance_mm < config.test.min_camera_distance_mm) {
    throw Error("GeneratorConfig: test distances must satisfy 0 < min <= max");
  }
  if (config.train.min_clutter_objects < 0 ||
      config.train.max_clutter_objects < config.train.min_clutter_objects) {
    throw Error("GeneratorConfig: clutter counts must satisfy 0 <= min <= max");
  }
  if (!(config.min_texture_mm > 0) ||
      !(config.min_texture_albedo > 0 && config.min_texture_albedo <= 1) ||
      config.max_texture_mm < config.min_texture_mm ||
      config.test.walls_per_scene < 0 || config.test.walls_per_scene > 100 ||
      config.test.photo_boxes_per_scene < 0 ||
      !(config.test.min_wall_distance_mm > 0) ||
      config.test.max_wall_distance_mm < config.test.min_wall_distance_mm) {
    throw Error(
        "GeneratorConfig: photo textures need 0 < min_texture_albedo <= 1, 0 < "
        "min_texture_mm <= "
        "max_texture_mm, 0 <= walls_per_scene <= 100, photo_boxes_per_scene "
        ">= 0 and 0 < min_wall_distance_mm <= max_wall_distance_mm");
  }
  if (!(config.color.min_saturation_scale >= 0.0 &&
        config.color.min_saturation_scale <= 1.0)) {
    throw Error("GeneratorConfig: min_saturation_scale must lie in [0, 1]");
  }
  if (!(config.object_color_gain_sigma >= 0.0 &&
        config.object_color_gain_sigma <= 1.0)) {
    throw Error("GeneratorConfig: object_color_gain_sigma must lie in [0, 1]");
  }
  ValidateLights(config.color);
}

// Renders the plans in parallel (one renderer per thread) and writes the
// images and each scene's JSON files.
GenerationSummary RenderPlans(const GeneratorConfig& config,
                              const MeshLibrary& library,
                              const std::vector<ImagePlan>& plans,
                              const std::string& output_root,
                              const std::string& split, const Rng& rng,
                              const char* label) {
  std::vector<ImageRecord> records(plans.size());
  std::unique_ptr<ProgressBar> progress;
  if (config.show_progress) {
    progress = std::make_unique<ProgressBar>(static_cast<int64_t>(plans.size()),
                                             label, "img");
  }
  // A scene written over an older one is refused by readers until it is
  // whole again: its scene_camera.json goes first, and is written last.
  for (const ImagePlan& plan : plans) {
    std::error_code ignored;
    fs::remove(
        SceneDir(output_root, split, plan.scene_id) + "/scene_camera.json",
        ignored);
  }
  std::string error;
  std::mutex error_mutex;
  const int threads =
      config.num_threads > 0 ? config.num_threads : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
  {
    std::unique_ptr<Renderer> renderer;
    std::vector<int> mesh_ids;
    try {
      renderer = std::make_unique<Renderer>(config.camera.width(),
                                            config.camera.height());
      for (const SceneMesh& m : library.meshes) {
        mesh_ids.push_back(renderer->AddMesh(m.mesh));
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(error_mutex);
      error = e.what();
    }
#pragma omp for schedule(dynamic, 1)
    for (int64_t i = 0; i < static_cast<int64_t>(plans.size()); ++i) {
      if (!renderer) continue;
      {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error.empty()) continue;
      }
      const ImagePlan& plan = plans[i];
      try {
        Rng image_rng =
            rng.Fork(static_cast<uint64_t>(plan.scene_id) * kSceneStride + 1 +
                     plan.im_id);
        // The planning draws came first from this stream; a second fork
        // keeps the rendering draws independent of them.
        Rng render_rng = image_rng.Fork(1);
        records[i] = RenderImage(config, library, mesh_ids, *renderer, plan,
                                 SceneDir(output_root, split, plan.scene_id),
                                 render_rng);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = e.what();
      }
      if (progress) progress->Advance();
    }
  }
  if (!error.empty()) throw Error(error);

  GenerationSummary summary;
  std::map<int, SceneGroundTruth> gt;
  std::map<int, SceneCameras> cameras;
  std::map<int, SceneGroundTruthInfo> info;
  for (size_t i = 0; i < plans.size(); ++i) {
    const ImagePlan& plan = plans[i];
    gt[plan.scene_id][plan.im_id] = records[i].gt;
    info[plan.scene_id][plan.im_id] = records[i].info;
    CameraRecord camera;
    camera.cam_K = config.camera.BopK();
    camera.depth_scale = config.depth_scale;
    cameras[plan.scene_id][plan.im_id] = camera;
    for (const InstanceInfo& instance : records[i].info) {
      summary.visib_fract.push_back(instance.visib_fract);
    }
  }
  // Each file is written whole or not at all (WriteFileAtomically), and
  // scene_camera.json, which a reader needs first, comes last: a run killed
  // before it leaves a scene that every reader refuses ("scene_camera.json:
  // file missing"), never one read without its ground truth.
  for (const auto& entry : gt) {
    const std::string dir = SceneDir(output_root, split, entry.first);
    WriteSceneGroundTruth(dir + "/scene_gt.json", entry.second);
    WriteSceneGroundTruthInfo(dir + "/scene_gt_info.json", info[entry.first]);
    WriteSceneCameras(dir + "/scene_camera.json", cameras[entry.first]);
  }
  summary.num_scenes = static_cast<int>(gt.size());
  summary.num_images = static_cast<int>(plans.size());
  return summary;
}

}  // namespace

Camera KinectCamera(int width, int height) {
  if (width <= 0 || height <= 0) {
    throw Error("KinectCamera: image size must be positive");
  }
  const double sx = width / 640.0, sy = height / 480.0;
  return Camera(572.4114 * sx, 573.57043 * sy, (325.2611 + 0.5) * sx - 0.5,
                (242.04899 + 0.5) * sy - 0.5, width, height);
}

GenerationSummary GenerateTrainSplit(const GeneratorConfig& config,
                                     const std::string& output_root,
                                     const Rng& rng, const std::string& split) {
  CheckConfig(config);
  const MeshLibrary library = LoadLibrary(config, rng);
  WriteDatasetFiles(config, library, output_root);
  std::vector<ImagePlan> plans;
  for (int target : library.targets) {
    const int scene_id = library.meshes[target].obj_id;
    for (int k = 0; k < config.images_per_scene; ++k) {
      Rng image_rng =
          rng.Fork(static_cast<uint64_t>(scene_id) * kSceneStride + 1 + k);
      ImagePlan plan = PlanTrainImage(config, library, target, image_rng);
      plan.scene_id = scene_id;
      plan.im_id = k;
      plans.push_back(std::move(plan));
    }
  }
  return RenderPlans(config, library, plans, output_root, split, rng,
                     "generating train split");
}

GenerationSummary GenerateTestSplit(const GeneratorConfig& config,
                                    const std::string& output_root,
                                    const Rng& rng, const std::string& split) {
  CheckConfig(config);
  const MeshLibrary library = LoadLibrary(config, rng);
  WriteDatasetFiles(config, library, output_root);
  std::vector<ImagePlan> plans;
  for (int scene_id = 0; scene_id < config.num_scenes; ++scene_id) {
    Rng scene_rng = rng.Fork(static_cast<uint64_t>(scene_id) * kSceneStride);
    const TableScene scene = ArrangeTable(config, library, scene_rng);
    for (int k = 0; k < config.images_per_scene; ++k) {
      Rng image_rng =
          rng.Fork(static_cast<uint64_t>(scene_id) * kSceneStride + 1 + k);
      ImagePlan plan = PlanTestImage(config, scene, image_rng);
      plan.scene_id = scene_id;
      plan.im_id = k;
      plans.push_back(std::move(plan));
    }
  }
  return RenderPlans(config, library, plans, output_root, split, rng,
                     "generating test split");
}

}  // namespace posesynth

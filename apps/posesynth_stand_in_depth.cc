// posesynth_stand_in_depth: gives the colour frames of a dataset without
// depth (such as LM-O's RGB frames) a stand-in depth image made from their
// ground truth: the annotated models at their poses on a plane fitted under
// them, before a wall, measured by the Kinect model (synth/stand_in_depth.h).
// Writes a BOP dataset (the frames' colour, the objects re-rendered over it,
// or one grey; the stand-in depth, the visible masks of the annotated objects
// in that geometry, the ground truth, the models) on which
// posesynth_estimate and posesynth_eval run as on any other. For measurement
// only: the geometry is idealised, so what fails there fails through the
// colour (docs/transfer.md).
//
//   posesynth_stand_in_depth --dataset=../shared/data/lmo_rgb --models=data/lmo
//       --output_dir=/tmp/lmo_stand_in
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app_flags.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_scene.h"
#include "posesynth/io/image_io.h"
#include "posesynth/render/render_allocator.h"
#include "posesynth/render/renderer.h"
#include "posesynth/synth/color_noise.h"
#include "posesynth/synth/primitive_meshes.h"
#include "posesynth/synth/stand_in_depth.h"

DEFINE_string(dataset, "", "Root of a BOP dataset with colour frames.");
DEFINE_string(split, "test", "Split whose frames get a stand-in depth.");
DEFINE_string(models, "",
              "Root of the BOP dataset holding models/ (and models_eval/), "
              "copied into the output; empty: --dataset.");
DEFINE_string(output_dir, "", "Root of the dataset written (required).");
DEFINE_double(plane_size_mm, 4000.0,
              "Side of the square support plane under the objects.");
DEFINE_double(wall_distance_mm, 2000.0,
              "A wall this far behind the objects' centre, perpendicular "
              "to the plane, facing the camera (0: no wall).");
DEFINE_int32(depth_shift_px, 0,
             "Shifts the depth image this many pixels to the right of the "
             "colour image: a registration error between the two sensors.");
DEFINE_string(object_colors, "real",
              "real: the frames' colours; rendered: the objects' pixels "
              "replaced by their renders with the generator's shading and "
              "camera (the generated frames' look on the real geometry); "
              "flat: every pixel mid-grey (what the depth alone gives).");
DEFINE_double(synth_noise_sigma, 3.0,
              "rendered colours: RGB sensor noise, 0..255 units");
DEFINE_double(synth_min_saturation_scale, 1.0,
              "rendered colours: saturation scaled by U(this, 1)");
DEFINE_int32(
    synth_max_lights, 1,
    "rendered colours: lights per image U{1..this} (at most 4), sharing the "
    "diffuse strength");
DEFINE_double(
    synth_light_color_spread, 0.0,
    "rendered colours: each light's R, G, B in the ratio (1 + w, 1, 1 - w), "
    "w ~ U(-this, this)");
DEFINE_bool(synth_projector_covers_view, false,
            "the Kinect model's projector lights the camera's whole view (as "
            "the real one); false: no depth in a band fx b / z px wide at the "
            "left edge, as in earlier stand-in sets");
DEFINE_double(depth_scale, 0.1, "stored uint16 * depth_scale = mm");
DEFINE_uint64(seed, 1, "Random seed of the depth noise and the colours.");

namespace posesynth {
namespace {

namespace fs = std::filesystem;

std::string ImagePath(const std::string& dir, int im_id) {
  char name[32];
  std::snprintf(name, sizeof(name), "/%06d.png", im_id);
  return dir + name;
}

std::string SceneDir(const std::string& root, const std::string& split,
                     int scene_id) {
  char name[16];
  std::snprintf(name, sizeof(name), "/%06d", scene_id);
  return root + "/" + split + name;
}

// Copies the directory `from` with its files into `to`, naming what failed.
void CopyDirectory(const fs::path& from, const fs::path& to) {
  std::error_code error;
  fs::create_directories(to, error);
  if (!error) {
    fs::copy(from, to,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing,
             error);
  }
  if (error) {
    throw Error(to.string() + ": cannot copy " + from.string() + " into it (" +
                error.message() + ")");
  }
}

int Run() {
  if (FLAGS_dataset.empty()) throw Error("--dataset is required");
  if (FLAGS_output_dir.empty()) throw Error("--output_dir is required");
  if (FLAGS_object_colors != "real" && FLAGS_object_colors != "rendered" &&
      FLAGS_object_colors != "flat") {
    throw Error("--object_colors must be real, rendered or flat, not '" +
                FLAGS_object_colors + "'");
  }
  if (!(FLAGS_plane_size_mm > 0.0)) {
    throw Error("--plane_size_mm must be positive");
  }
  if (!(FLAGS_wall_distance_mm >= 0.0)) {
    throw Error("--wall_distance_mm must be 0 (no wall) or positive");
  }
  const BopDataset dataset(FLAGS_dataset);
  const BopDataset models(FLAGS_models.empty() ? FLAGS_dataset : FLAGS_models);
  for (const char* dir : {"models", "models_eval"}) {
    const fs::path from = fs::path(models.root()) / dir;
    if (fs::exists(from)) CopyDirectory(from, fs::path(FLAGS_output_dir) / dir);
  }

  ColorNoiseConfig color;
  color.noise_sigma = FLAGS_synth_noise_sigma;
  color.min_saturation_scale = FLAGS_synth_min_saturation_scale;
  color.max_lights = FLAGS_synth_max_lights;
  color.light_color_spread = FLAGS_synth_light_color_spread;
  ValidateLights(color);
  KinectNoiseConfig kinect_config;
  kinect_config.projector_covers_view = FLAGS_synth_projector_covers_view;
  const KinectNoiseModel kinect(kinect_config);
  const Rng rng(FLAGS_seed);
  std::unique_ptr<Renderer> renderer;
  std::map<int, int> mesh_ids;  // obj_id -> renderer mesh; -1: the plane
  std::map<int, Eigen::Matrix3Xd> vertices_mm;  // obj_id -> model points

  for (int scene_id : dataset.SceneIds(FLAGS_split)) {
    const std::vector<int> im_ids = dataset.ImageIds(FLAGS_split, scene_id);
    const std::string scene_dir =
        SceneDir(FLAGS_output_dir, FLAGS_split, scene_id);
    SceneGroundTruth gt;
    SceneGroundTruthInfo gt_info;
    SceneCameras cameras;
    ProgressBar progress(static_cast<int64_t>(im_ids.size()),
                         "scene " + std::to_string(scene_id), "img");
    for (int im_id : im_ids) {
      const Frame frame = dataset.LoadFrame(FLAGS_split, scene_id, im_id);
      const std::string name = dataset.ScenePath(FLAGS_split, scene_id) +
                               " image " + std::to_string(im_id);
      if (frame.rgb.empty()) throw Error(name + ": no colour image");
      if (frame.gt.size() < 3) {
        throw Error(name + ": " + std::to_string(frame.gt.size()) +
                    " annotated objects; the support plane needs 3");
      }
      if (!renderer) {
        renderer = std::make_unique<Renderer>(frame.camera.width(),
                                              frame.camera.height());
        Rng plane_rng = rng.Fork(0);
        mesh_ids[-1] = renderer->AddMesh(MakeTexturedPlane(
            static_cast<float>(FLAGS_plane_size_mm), 8, plane_rng));
      }
      std::vector<RenderObject> objects;
      std::vector<Eigen::Matrix3Xd> points_mm;
      for (size_t k = 0; k < frame.gt.size(); ++k) {
        const int obj_id = frame.gt[k].obj_id;
        if (!mesh_ids.count(obj_id)) {
          const Mesh mesh = models.LoadModel(obj_id).mesh;
          mesh_ids[obj_id] = renderer->AddMesh(mesh);
          Eigen::Matrix3Xd& v = vertices_mm[obj_id];
          v.resize(3, static_cast<Eigen::Index>(mesh.vertices_mm.size()));
          for (size_t i = 0; i < mesh.vertices_mm.size(); ++i) {
            v.col(static_cast<Eigen::Index>(i)) =
                mesh.vertices_mm[i].cast<double>();
          }
        }
        const Pose& pose = frame.gt[k].pose;
        points_mm.push_back((pose.rotation() * vertices_mm[obj_id]).colwise() +
                            pose.translation_mm());
        objects.push_back(
            {mesh_ids[obj_id], pose, static_cast<uint16_t>(k + 1)});
      }
      const std::vector<RenderObject> only_objects = objects;
      const SupportPlane plane = FitSupportPlane(points_mm);
      objects.push_back({mesh_ids[-1], SupportPlanePose(plane),
                         static_cast<uint16_t>(frame.gt.size() + 1)});
      const std::optional<Pose> wall =
          FLAGS_wall_distance_mm > 0.0
              ? BackWallPose(plane, FLAGS_wall_distance_mm, FLAGS_plane_size_mm)
              : std::nullopt;
      if (wall) {
        objects.push_back(
            {mesh_ids[-1], *wall, static_cast<uint16_t>(frame.gt.size() + 2)});
      }

      Rng image_rng = rng.Fork(1 + static_cast<uint64_t>(scene_id) * 1000000 +
                               static_cast<uint64_t>(im_id));
      const StandInRender stand_in = RenderStandInDepth(
          *renderer, frame.camera, objects, kinect, image_rng);
      cv::Mat depth_mm = stand_in.depth_mm;
      if (FLAGS_depth_shift_px != 0) {
        const cv::Mat shift =
            (cv::Mat_<double>(2, 3) << 1, 0, FLAGS_depth_shift_px, 0, 1, 0);
        cv::warpAffine(depth_mm.clone(), depth_mm, shift, depth_mm.size(),
                       cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0.0);
      }
      cv::Mat rgb = frame.rgb.clone();
      if (FLAGS_object_colors == "flat") rgb.setTo(cv::Scalar::all(128));
      if (FLAGS_object_colors == "rendered") {
        const RenderOutput render = renderer->Render(
            frame.camera, only_objects, RandomShading(color, image_rng));
        ApplyColorNoise(render.color, color, image_rng)
            .copyTo(rgb, render.label > 0);
      }
      WriteColorImage(ImagePath(scene_dir + "/rgb", im_id), rgb);
      WriteDepthImage(ImagePath(scene_dir + "/depth", im_id), depth_mm,
                      FLAGS_depth_scale);
      // Each annotated object where it is front-most among the annotated
      // objects, the plane and the wall. The frame's other clutter is not
      // modelled: where it hides an object, the mask still holds the object.
      const BopDataset written(FLAGS_output_dir);
      for (size_t k = 0; k < frame.gt.size(); ++k) {
        cv::Mat visible;
        cv::compare(stand_in.label, cv::Scalar(static_cast<double>(k + 1)),
                    visible, cv::CMP_EQ);
        WriteMaskImage(written.MaskVisibPath(FLAGS_split, scene_id, im_id,
                                             static_cast<int>(k)),
                       visible);
      }
      gt[im_id] = frame.gt;
      gt_info[im_id] = frame.gt_info;
      CameraRecord camera;
      camera.cam_K = frame.camera.BopK();
      camera.depth_scale = FLAGS_depth_scale;
      cameras[im_id] = camera;
      LOG(INFO) << name << ": support plane normal " << plane.normal.transpose()
                << ", " << plane.offset_mm << " mm from the camera";
      progress.Advance();
    }
    WriteSceneGroundTruth(scene_dir + "/scene_gt.json", gt);
    if (!gt_info.begin()->second.empty()) {
      WriteSceneGroundTruthInfo(scene_dir + "/scene_gt_info.json", gt_info);
    }
    // Last, as posesynth_generate does: a reader needs it first.
    WriteSceneCameras(scene_dir + "/scene_camera.json", cameras);
  }
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_stand_in_depth",
      "posesynth_stand_in_depth --dataset=DIR --output_dir=DIR [--models=DIR] "
      "[--object_colors=real|rendered|flat]\n"
      "A stand-in depth from the ground truth for colour frames without "
      "depth.",
      argc, argv, [] {
        LOG(INFO) << "posesynth_stand_in_depth: seed " << FLAGS_seed << "\n"
                  << gflags::CommandlineFlagsIntoString();
        posesynth::ConfigureAllocatorForRendering();
        return posesynth::Run();
      });
}

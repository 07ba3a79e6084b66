// posesynth_generate: writes a synthetic BOP dataset (train or test split)
// of real models in cluttered, occluded scenes with Kinect-like depth.
//
//   posesynth_generate --flagfile=configs/small.flags --synth_split=test
//       --synth_output_dir=/tmp/lmo_synth

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "app_flags.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/render/render_allocator.h"
#include "posesynth/synth/dataset_generator.h"

DEFINE_string(synth_models_root, "data/lmo",
              "BOP dataset root whose models/ holds the target objects");
DEFINE_string(synth_obj_ids, "",
              "comma-separated target object ids; empty: every model of "
              "models_info.json");
DEFINE_string(synth_distractor_roots, "data/lm_extra",
              "comma-separated BOP roots whose models are distractors");
DEFINE_string(synth_split, "test", "train or test");
DEFINE_string(synth_split_name, "",
              "split directory name; empty: --synth_split");
DEFINE_string(synth_output_dir, "", "output dataset root (required)");
DEFINE_int32(synth_num_scenes, 1, "test split: scenes (table arrangements)");
DEFINE_int32(synth_images_per_scene, 10,
             "views per scene (train: per target object)");
DEFINE_int32(synth_width, 640,
             "image width (intrinsics: LM-O's Kinect scaled)");
DEFINE_int32(synth_height, 480, "image height");
DEFINE_double(synth_occlusion_level, 1.0,
              "test split: 0 little occlusion, 1 about LM-O's, >1 more");
DEFINE_bool(synth_depth_noise, true, "Kinect depth model (off: exact depth)");
DEFINE_bool(synth_color_noise, true, "RGB sensor noise, blur, colour jitter");
DEFINE_double(synth_depth_scale, 0.1, "stored uint16 * depth_scale = mm");
DEFINE_int32(synth_max_render_triangles, 0,
             "decimate meshes for rendering to at most this (0: full meshes)");
DEFINE_int32(synth_num_primitives, 12, "random boxes and cylinders");
DEFINE_int32(synth_distractors_per_scene, 8,
             "test split: distractors per scene");
DEFINE_int32(synth_targets_per_scene, -1,
             "test split: targets per scene (-1: all of them)");
DEFINE_double(synth_min_distance_mm, 400.0, "train: nearest camera distance");
DEFINE_double(synth_max_distance_mm, 1500.0, "train: farthest camera distance");
DEFINE_double(synth_min_camera_distance_mm, 500.0, "test: nearest camera");
DEFINE_double(synth_max_camera_distance_mm, 1500.0, "test: farthest camera");
DEFINE_double(synth_min_elevation_deg, 15.0, "test: lowest camera elevation");
DEFINE_double(synth_max_elevation_deg, 70.0, "test: highest camera elevation");
DEFINE_bool(synth_elevation_follows_occlusion, true,
            "test: the occlusion level lowers the highest elevation");
DEFINE_string(synth_texture_paths, "",
              "photographs (files or directories, comma-separated) on the "
              "table, walls, backdrop and photo boxes; empty: procedural");
DEFINE_double(synth_min_texture_mm, 200.0, "smallest side of a photo, mm");
DEFINE_double(synth_max_texture_mm, 1200.0, "largest side of a photo, mm");
DEFINE_double(synth_min_texture_albedo, 1.0,
              "a photo surface reflects U(this, 1) of its photograph");
DEFINE_double(synth_object_color_gain_sigma, 0.0,
              "each mesh-coloured surface's colour is scaled per image and "
              "channel by exp(N(0, this)); 0: untinted");
DEFINE_int32(synth_walls_per_scene, 0, "test, with photos: walls per table");
DEFINE_double(synth_min_wall_distance_mm, 1500.0,
              "test: nearest wall to the table's centre");
DEFINE_double(synth_max_wall_distance_mm, 3000.0,
              "test: farthest wall to the table's centre");
DEFINE_int32(synth_photo_boxes_per_scene, 0,
             "test, with photos: photo-covered boxes (40-450 mm) per table");
DEFINE_double(synth_noise_sigma, 3.0, "RGB sensor noise, 0..255 units");
DEFINE_bool(synth_projector_covers_view, false,
            "the Kinect model's projector lights the camera's whole view (as "
            "the real one); false: no depth in a band fx b / z px wide at the "
            "left edge, as in earlier datasets");
DEFINE_double(synth_min_saturation_scale, 1.0,
              "colour saturation scaled by U(this, 1) per image");
DEFINE_int32(synth_max_lights, 1,
             "lights per image U{1..this} (at most 4), sharing the "
             "diffuse strength");
DEFINE_double(synth_light_color_spread, 0.0,
              "each light's R, G, B in the ratio (1 + w, 1, 1 - w), "
              "w ~ U(-this, this)");
DEFINE_uint64(synth_seed, 1,
              "random seed; the output depends only on it and "
              "the flags");
DEFINE_int32(synth_num_threads, 0,
             "threads (0: all cores); no effect on output");

namespace {

// The visible-fraction histogram in 10% bins, as a table and as CSV/JSON.
void Report(const posesynth::GenerationSummary& summary,
            const std::string& output_dir, const std::string& split,
            uint64_t seed) {
  std::vector<int> bins(10, 0);
  int below_half = 0, below_tenth = 0;
  for (double v : summary.visib_fract) {
    CHECK(v >= 0.0 && v <= 1.0) << "visib_fract " << v << " outside [0, 1]";
    bins[std::min(9, static_cast<int>(v * 10.0))]++;
    below_half += v < 0.5;
    below_tenth += v < 0.1;
  }
  const double n = std::max<size_t>(1, summary.visib_fract.size());
  std::printf("\n%s split: %d scenes, %d images, %zu annotated instances\n",
              split.c_str(), summary.num_scenes, summary.num_images,
              summary.visib_fract.size());
  std::printf("visib_fract    instances   share\n");
  const std::string csv_path = output_dir + "/" + split + "_visib_fract.csv";
  std::ostringstream csv;
  csv << "bin_low,bin_high,instances,share\n";
  for (int b = 0; b < 10; ++b) {
    std::printf("[%.1f, %.1f%c  %9d  %5.1f%%\n", b / 10.0, (b + 1) / 10.0,
                b == 9 ? ']' : ')', bins[b], 100.0 * bins[b] / n);
    csv << b / 10.0 << "," << (b + 1) / 10.0 << "," << bins[b] << ","
        << bins[b] / n << "\n";
  }
  std::printf("below 50%% visible: %.1f%%   below 10%% visible: %.1f%%\n",
              100.0 * below_half / n, 100.0 * below_tenth / n);
  std::ostringstream json;
  json << "{\n \"split\": \"" << split << "\",\n \"seed\": " << seed
       << ",\n \"scenes\": " << summary.num_scenes
       << ",\n \"images\": " << summary.num_images
       << ",\n \"instances\": " << summary.visib_fract.size()
       << ",\n \"fraction_below_50_visible\": " << below_half / n
       << ",\n \"fraction_below_10_visible\": " << below_tenth / n << "\n}\n";
  posesynth::WriteFileAtomically(csv_path, csv.str());
  posesynth::WriteFileAtomically(output_dir + "/" + split + "_generation.json",
                                 json.str());
  LOG(INFO) << "histogram: " << csv_path;
}

}  // namespace

namespace {

// Generates the split the flags describe.
int Run() {
  if (FLAGS_synth_output_dir.empty()) {
    throw posesynth::Error("--synth_output_dir is required");
  }
  if (FLAGS_synth_split != "train" && FLAGS_synth_split != "test") {
    throw posesynth::Error("--synth_split must be train or test, not '" +
                           FLAGS_synth_split + "'");
  }
  posesynth::GeneratorConfig config;
  config.models_root = FLAGS_synth_models_root;
  config.obj_ids = posesynth::ParseIdList("synth_obj_ids", FLAGS_synth_obj_ids);
  config.distractor_roots = posesynth::SplitList(FLAGS_synth_distractor_roots);
  config.num_primitives = FLAGS_synth_num_primitives;
  config.max_render_triangles = FLAGS_synth_max_render_triangles;
  config.camera =
      posesynth::KinectCamera(FLAGS_synth_width, FLAGS_synth_height);
  config.num_scenes = FLAGS_synth_num_scenes;
  config.images_per_scene = FLAGS_synth_images_per_scene;
  config.depth_scale = FLAGS_synth_depth_scale;
  config.depth_noise = FLAGS_synth_depth_noise;
  config.color_noise = FLAGS_synth_color_noise;
  config.train.min_distance_mm = FLAGS_synth_min_distance_mm;
  config.train.max_distance_mm = FLAGS_synth_max_distance_mm;
  config.test.targets_per_scene = FLAGS_synth_targets_per_scene;
  config.test.distractors_per_scene = FLAGS_synth_distractors_per_scene;
  config.test.min_camera_distance_mm = FLAGS_synth_min_camera_distance_mm;
  config.test.max_camera_distance_mm = FLAGS_synth_max_camera_distance_mm;
  config.test.min_elevation_deg = FLAGS_synth_min_elevation_deg;
  config.test.max_elevation_deg = FLAGS_synth_max_elevation_deg;
  config.test.occlusion_level = FLAGS_synth_occlusion_level;
  config.test.elevation_follows_occlusion =
      FLAGS_synth_elevation_follows_occlusion;
  config.texture_paths = posesynth::SplitList(FLAGS_synth_texture_paths);
  config.min_texture_mm = FLAGS_synth_min_texture_mm;
  config.max_texture_mm = FLAGS_synth_max_texture_mm;
  config.min_texture_albedo = FLAGS_synth_min_texture_albedo;
  config.object_color_gain_sigma = FLAGS_synth_object_color_gain_sigma;
  config.test.walls_per_scene = FLAGS_synth_walls_per_scene;
  config.test.min_wall_distance_mm = FLAGS_synth_min_wall_distance_mm;
  config.test.max_wall_distance_mm = FLAGS_synth_max_wall_distance_mm;
  config.test.photo_boxes_per_scene = FLAGS_synth_photo_boxes_per_scene;
  config.color.noise_sigma = FLAGS_synth_noise_sigma;
  config.kinect.projector_covers_view = FLAGS_synth_projector_covers_view;
  config.color.min_saturation_scale = FLAGS_synth_min_saturation_scale;
  config.color.max_lights = FLAGS_synth_max_lights;
  config.color.light_color_spread = FLAGS_synth_light_color_spread;
  config.num_threads = FLAGS_synth_num_threads;
  config.show_progress = true;

  LOG(INFO) << "posesynth_generate, seed " << FLAGS_synth_seed << "\n"
            << gflags::CommandlineFlagsIntoString();
  const posesynth::Rng rng(FLAGS_synth_seed);
  const std::string split_name = FLAGS_synth_split_name.empty()
                                     ? FLAGS_synth_split
                                     : FLAGS_synth_split_name;
  const posesynth::GenerationSummary summary =
      FLAGS_synth_split == "train"
          ? posesynth::GenerateTrainSplit(config, FLAGS_synth_output_dir, rng,
                                          split_name)
          : posesynth::GenerateTestSplit(config, FLAGS_synth_output_dir, rng,
                                         split_name);
  Report(summary, FLAGS_synth_output_dir, split_name, FLAGS_synth_seed);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_generate",
      "Writes a synthetic BOP dataset: --synth_split=train (each object alone "
      "over clutter) or test (cluttered, occluded table scenes).",
      argc, argv, [] {
        // Renders every image.
        posesynth::ConfigureAllocatorForRendering();
        return Run();
      });
}

#pragma once

#include <string>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/rng.h"
#include "posesynth/synth/color_noise.h"
#include "posesynth/synth/kinect_noise.h"

namespace posesynth {

// The intrinsics of LM-O's Kinect (fx 572.4114, fy 573.57043, cx 325.2611,
// cy 242.04899 at 640x480) scaled to width x height. With integer pixel
// coordinates at pixel centres, a scale s = width / 640 maps
//   fx' = s fx,   cx' = s (cx + 0.5) - 0.5   (and likewise fy', cy').
Camera KinectCamera(int width, int height);

// The train split: each target object alone, seen from a view sphere, in
// front of a cluttered, textured background (Brachmann et al. 2014, Sec. 4:
// training images of the isolated object on varied backgrounds).
struct TrainSplitConfig {
  double min_distance_mm = 400.0;  // camera to object centre
  double max_distance_mm = 1500.0;
  // Viewpoint on the sphere around the object: elevation above the object's
  // x-y plane (drawn uniformly on the sphere's zone), any azimuth, and an
  // in-plane rotation of the camera about its axis in [-max, max].
  double min_elevation_deg = -90.0;
  double max_elevation_deg = 90.0;
  double max_inplane_deg = 180.0;
  // Clutter behind the object: other models, boxes and cylinders, in front
  // of a textured plane.
  int min_clutter_objects = 2;
  int max_clutter_objects = 8;
};

// The test split: cluttered scenes of real models resting on a table plane
// in stable poses, seen from above, occluding one another (like LM-O).
struct TestSplitConfig {
  int targets_per_scene = -1;             // -1: every target object, once
  int distractors_per_scene = 8;          // other models, boxes, cylinders
  double min_camera_distance_mm = 500.0;  // to the look-at point
  double max_camera_distance_mm = 1500.0;
  double min_elevation_deg = 15.0;  // of the camera above the table
  double max_elevation_deg = 70.0;
  // 0: objects spread out, little occlusion; 1: about LM-O's distribution
  // of visible fraction; larger: denser tables and lower cameras.
  double occlusion_level = 1.0;
  // Whether the occlusion level lowers the highest elevation (see
  // PlanTestImage). Off, elevations cover [min, max] whatever the level:
  // LM-O's real frames see their objects from 10 to 88 degrees.
  bool elevation_follows_occlusion = true;
  // With photo textures (GeneratorConfig::texture_paths): vertical walls
  // around the table at wall distances from its centre, and box distractors
  // (edges 40-450 mm: books, boxes, screens) covered with photographs.
  int walls_per_scene = 0;
  double min_wall_distance_mm = 1500.0;
  double max_wall_distance_mm = 3000.0;
  int photo_boxes_per_scene = 0;
};

// Everything the generator needs. Meshes come from BOP dataset roots
// (<root>/models/obj_XXXXXX.ply + models_info.json).
struct GeneratorConfig {
  std::string models_root;   // holds the target objects, e.g. data/lmo
  std::vector<int> obj_ids;  // targets; empty: all of models_info.json
  // Roots whose every model is a distractor (never annotated), e.g.
  // data/lm_extra. Target objects are never distractors: where they appear
  // they are annotated.
  std::vector<std::string> distractor_roots;
  int num_primitives = 12;          // random boxes and cylinders (distractors)
  int num_background_textures = 8;  // textured planes (tables, walls)
  // Photographs (files or directories of .jpg/.png/.webp) for the table,
  // the walls, the backdrop and the photo boxes (PhotoTextures); empty:
  // procedural textures and a random colour backdrop. A texture covers a
  // square of side [min, max] mm on its surface.
  std::vector<std::string> texture_paths;
  double min_texture_mm = 200.0;
  double max_texture_mm = 1200.0;
  // Each textured surface reflects U(min_texture_albedo, 1) of its
  // photograph: photographs are exposed brighter than most rooms.
  double min_texture_albedo = 1.0;
  // The scanned models' vertex colours are one camera's record of the
  // objects; another camera sees each object in its own tint. Each surface
  // with its mesh's own colours has them scaled, per image and per channel,
  // by exp(N(0, sigma)); 0: drawn not at all (earlier datasets unchanged).
  double object_color_gain_sigma = 0.0;
  // Meshes are decimated to at most this many triangles for rendering
  // (0: full meshes). Poses and masks then refer to the decimated surface.
  int max_render_triangles = 0;

  Camera camera = KinectCamera(640, 480);
  // Test split: scenes (table arrangements) and camera views per scene.
  // Train split: one scene per target object, scene_id = obj_id, with
  // images_per_scene views; num_scenes is not used.
  int num_scenes = 1;
  int images_per_scene = 10;
  double depth_scale = 0.1;  // stored uint16 * depth_scale = mm

  bool depth_noise = true;  // Kinect model; off: exact rendered depth
  bool color_noise = true;  // sensor noise, blur, colour jitter
  KinectNoiseConfig kinect;
  ColorNoiseConfig color;
  TrainSplitConfig train;
  TestSplitConfig test;

  int num_threads = 0;  // 0: OpenMP's default; results do not depend on it
  bool show_progress = false;
};

// What a run produced: the visible fraction of every annotated instance
// (for the occlusion histogram) and the counts.
struct GenerationSummary {
  int num_scenes = 0;
  int num_images = 0;
  std::vector<double> visib_fract;
};

// Writes a complete BOP dataset under output_root: models/ (target models
// only, with their ids, and models_eval/ when the source has it),
// models_info.json, camera.json, and the split <output_root>/<split>/
// <scene_id:06d>/ with rgb/, depth/ (uint16, config.depth_scale), mask/,
// mask_visib/, scene_gt.json, scene_camera.json, scene_gt_info.json.
// Scene s draws its layout from rng.Fork(s * 100000) and its image k from
// rng.Fork(s * 100000 + 1 + k), so the files depend only on the configuration
// and the seed, not on the number of threads. Throws posesynth::Error naming
// the file or setting at fault. Every file is written whole or not at all
// (a temporary renamed), a scene's scene_camera.json last: a run killed
// part-way leaves whole files, and scenes without scene_camera.json that a
// BopDataset refuses; running it again rewrites them all.
GenerationSummary GenerateTrainSplit(const GeneratorConfig& config,
                                     const std::string& output_root,
                                     const Rng& rng,
                                     const std::string& split = "train");
GenerationSummary GenerateTestSplit(const GeneratorConfig& config,
                                    const std::string& output_root,
                                    const Rng& rng,
                                    const std::string& split = "test");

}  // namespace posesynth

// posesynth_make_test_data <kind> <dir>: writes the shared test data `kind`
// into dir, for the ctest set-up test TestData.<kind> (tests/CMakeLists.txt),
// or for a test program run by hand (tests/shared_test_data.h). The data are
// generated with the synth module and, where the tests need a forest,
// trained with the forest module: the test programs that read them link
// neither module when it is above theirs.
//
// Kinds:
//   tiny_estimation   dataset/ (train split: 40 views of LM-O 5 alone; test
//                     split: 1 table x 2 images at 160x120), forest.bin (3
//                     trees trained on the train split)
//   train_forest_app  dataset/ (train: 4 tables x 2 images of LM-O 8; test:
//                     1 table x 1 image whose mask_visib loses the left half
//                     of the object, as an occluder that is not annotated)
//   forest_bop        dataset/ (train: 40 tables x 4 images of LM-O 6 and 8
//                     with lm_extra distractors; test: 3 tables x 3 images),
//                     forest.bin (4 trees trained on the train split as
//                     tests/forest/forest_bop_testing.h says)
//   train_cnn_app     dataset/ (test split: 6 tables x 4 images of lm_extra 4
//                     and 15), forest.bin (3 trees trained on it)
//
// dir is written whole or not at all: the data go to dir.partial, renamed
// to dir at the end.

#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "../forest/forest_bop_testing.h"
#include "posesynth/core/rng.h"
#include "posesynth/forest/forest.h"
#include "posesynth/forest/forest_training_data.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/image_io.h"
#include "posesynth/synth/dataset_generator.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kLmo = POSESYNTH_SOURCE_DIR "/data/lmo";
const std::string kLmExtra = POSESYNTH_SOURCE_DIR "/data/lm_extra";

// The generator settings of the programs' tests: 160x120 tables of the
// objects obj_ids of models_root, meshes decimated to 3000 triangles, 3
// boxes and cylinders, one distractor model per table, cameras 0.5-0.7 m
// away, little occlusion.
GeneratorConfig TinyTablesConfig(const std::string& models_root,
                                 const std::vector<int>& obj_ids) {
  GeneratorConfig config;
  config.models_root = models_root;
  config.obj_ids = obj_ids;
  config.num_primitives = 3;
  config.num_background_textures = 2;
  config.max_render_triangles = 3000;
  config.camera = KinectCamera(160, 120);
  config.num_threads = 2;
  config.test.distractors_per_scene = 1;
  config.test.min_camera_distance_mm = 500.0;
  config.test.max_camera_distance_mm = 700.0;
  config.test.occlusion_level = 0.2;
  return config;
}

void MakeTinyEstimation(const std::string& dir) {
  constexpr int kObjId = 5;  // LM-O can
  const std::string root = dir + "/dataset";
  GeneratorConfig config = TinyTablesConfig(kLmo, {kObjId});
  config.train.min_distance_mm = 450.0;
  config.train.max_distance_mm = 800.0;
  config.train.min_elevation_deg = 20.0;
  config.train.max_elevation_deg = 85.0;
  config.train.max_inplane_deg = 30.0;
  config.images_per_scene = 40;
  GenerateTrainSplit(config, root, Rng(1));
  config.num_scenes = 1;
  config.images_per_scene = 2;
  GenerateTestSplit(config, root, Rng(2));

  TrainingDataOptions options;
  options.obj_ids = {kObjId};
  options.object_pixels_per_image = 300;
  options.background_pixels_per_image = 300;
  options.max_render_triangles = 3000;
  options.num_threads = 2;
  options.show_progress = false;
  const TrainingSet training_set =
      BuildTrainingSet(BopDataset(root), options, Rng(3));
  ForestParameters parameters;
  parameters.num_trees = 3;
  parameters.max_depth = 16;
  parameters.min_samples_per_node = 10;
  parameters.features_per_node = 100;
  // 5 px*m at the 160x120 image's focal length spans about the paper's
  // 20 px*m at 572 px.
  parameters.max_offset_pxm = 5.0;
  Forest::Train(training_set, parameters, 4, 2, false)
      .Save(dir + "/forest.bin");
}

void MakeTrainForestApp(const std::string& dir) {
  constexpr int kObjId = 8;  // LM-O driller
  const std::string root = dir + "/dataset";
  GeneratorConfig config = TinyTablesConfig(kLmo, {kObjId});
  config.num_scenes = 4;
  config.images_per_scene = 2;
  GenerateTestSplit(config, root, Rng(1), "train");
  config.num_scenes = 1;
  config.images_per_scene = 1;
  GenerateTestSplit(config, root, Rng(2), "test");
  // An occluder that is not annotated, as the distractors are: the left
  // half of the driller's visible pixels leave its mask_visib, while a
  // rendering of the annotated objects still draws them.
  const std::string mask_path = BopDataset(root).MaskVisibPath("test", 0, 0, 0);
  cv::Mat mask = ReadMaskImage(mask_path);
  const cv::Rect box = cv::boundingRect(mask);
  mask(cv::Rect(box.x, box.y, box.width / 2, box.height)).setTo(0);
  WriteMaskImage(mask_path, mask);
}

void MakeForestBop(const std::string& dir) {
  const std::string root = dir + "/dataset";
  GeneratorConfig config;
  config.models_root = kLmo;
  config.obj_ids = testing::kForestBopObjIds;
  config.distractor_roots = {kLmExtra};
  config.num_primitives = 4;
  config.num_background_textures = 3;
  config.max_render_triangles = 3000;
  config.camera = KinectCamera(160, 120);
  config.num_threads = 2;
  config.test.distractors_per_scene = 3;
  config.test.min_camera_distance_mm = 500.0;
  config.test.max_camera_distance_mm = 800.0;
  config.test.occlusion_level = 0.3;
  // Training tables and test tables from the same generator, other seeds
  // (as scripts/demo.sh trains its forest).
  config.num_scenes = 40;
  config.images_per_scene = 4;
  GenerateTestSplit(config, root, Rng(1), "train");
  config.num_scenes = 3;
  config.images_per_scene = 3;
  GenerateTestSplit(config, root, Rng(2), "test");

  const TrainingSet training_set =
      BuildTrainingSet(BopDataset(root), testing::ForestBopTrainingOptions(),
                       Rng(testing::kForestBopTrainingSetSeed));
  Forest::Train(training_set, testing::ForestBopParameters(),
                testing::kForestBopForestSeed, testing::kForestBopThreads,
                false)
      .Save(dir + "/forest.bin");
}

void MakeTrainCnnApp(const std::string& dir) {
  const std::string root = dir + "/dataset";
  GeneratorConfig config = TinyTablesConfig(kLmExtra, {4, 15});
  config.distractor_roots = {kLmo};
  config.test.distractors_per_scene = 2;
  config.num_scenes = 6;
  config.images_per_scene = 4;
  GenerateTestSplit(config, root, Rng(1), "test");

  TrainingDataOptions options;
  options.split = "test";
  options.obj_ids = {4, 15};
  options.object_pixels_per_image = 300;
  options.background_pixels_per_image = 300;
  options.max_render_triangles = 3000;
  options.num_threads = 2;
  options.show_progress = false;
  ForestParameters parameters;
  parameters.max_depth = 16;
  parameters.min_samples_per_node = 10;
  parameters.features_per_node = 100;
  parameters.max_offset_pxm = 5.0;
  Forest::Train(BuildTrainingSet(BopDataset(root), options, Rng(2)), parameters,
                3, 2, false)
      .Save(dir + "/forest.bin");
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc != 3) {
    std::cerr << "usage: posesynth_make_test_data <kind> <dir>\n";
    return 2;
  }
  const std::string kind = argv[1];
  const std::string dir = argv[2];
  const std::string partial = dir + ".partial";
  fs::remove_all(dir);
  fs::remove_all(partial);
  fs::create_directories(partial);
  try {
    if (kind == "tiny_estimation") {
      posesynth::MakeTinyEstimation(partial);
    } else if (kind == "train_forest_app") {
      posesynth::MakeTrainForestApp(partial);
    } else if (kind == "forest_bop") {
      posesynth::MakeForestBop(partial);
    } else if (kind == "train_cnn_app") {
      posesynth::MakeTrainCnnApp(partial);
    } else {
      std::cerr << "posesynth_make_test_data: unknown kind " << kind << "\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "posesynth_make_test_data: " << kind << ": " << e.what()
              << "\n";
    return 1;
  }
  fs::rename(partial, dir);
  return 0;
}

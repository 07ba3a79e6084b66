#pragma once

// The forest of ForestBopTest (tests/forest/forest_bop_test.cc), trained
// once per ctest run by posesynth_make_test_data forest_bop: how its
// training set is drawn and its trees grown, shared by the program that
// trains it and the tests that draw the same training set again.

#include <cstdint>
#include <vector>

#include "posesynth/forest/forest_parameters.h"
#include "posesynth/forest/forest_training_data.h"

namespace posesynth {
namespace testing {

// LM-O cat and driller: neither symmetric, so a coordinate has one answer.
inline const std::vector<int> kForestBopObjIds = {6, 8};

// The seeds of the training set (Rng) and of the forest (Forest::Train).
constexpr uint64_t kForestBopTrainingSetSeed = 3;
constexpr uint64_t kForestBopForestSeed = 4;
constexpr int kForestBopThreads = 2;

inline TrainingDataOptions ForestBopTrainingOptions() {
  TrainingDataOptions options;
  options.obj_ids = kForestBopObjIds;
  options.object_pixels_per_image = 300;
  options.background_pixels_per_image = 600;
  options.max_render_triangles = 3000;
  options.num_threads = kForestBopThreads;
  options.show_progress = false;
  return options;
}

inline ForestParameters ForestBopParameters() {
  ForestParameters parameters;
  parameters.max_depth = 20;
  parameters.min_samples_per_node = 10;
  parameters.features_per_node = 100;
  // 5 px*m at the 160x120 image's focal length of 143 px span the ~35 mm
  // of the paper's 20 px*m at 572 px.
  parameters.max_offset_pxm = 5.0;
  return parameters;
}

}  // namespace testing
}  // namespace posesynth

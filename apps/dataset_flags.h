#pragma once

// The flags of the programs that estimate poses on a split of a BOP dataset
// with a trained forest (posesynth_estimate, posesynth_ablate): one name
// per concept, whichever program reads it.

#include <gflags/gflags.h>

#include <algorithm>
#include <map>
#include <string>
#include <thread>

#include "posesynth/estimate/dataset_runner.h"

DEFINE_string(dataset, "", "BOP dataset root (required)");
DEFINE_string(split, "test", "split of the dataset");
DEFINE_string(objects, "",
              "comma-separated object ids; empty: every object of the forest");
DEFINE_string(forest, "", "forest file from posesynth_train_forest (required)");
DEFINE_int32(threads, 1, "frames estimated in parallel (one energy each)");
DEFINE_uint64(seed, 1,
              "random seed of the hypotheses and refinement (per frame or "
              "instance a fork of Rng(seed), whatever the thread)");

namespace posesynth {

// The runner's inputs on --split with --threads threads; the dataset, forest
// and models stay the caller's.
inline DatasetRunInputs RunInputsFromFlags(
    const BopDataset& dataset, const Forest& forest,
    const std::map<int, ObjectModel>& models, const std::string& progress) {
  DatasetRunInputs inputs;
  inputs.dataset = &dataset;
  inputs.split = FLAGS_split;
  inputs.forest = &forest;
  inputs.models = &models;
  inputs.num_threads = FLAGS_threads;
  inputs.progress_label = progress;
  return inputs;
}

// The torch threads of each frame's network when --threads frames run in
// parallel: the cores shared among them, at least one.
inline int TorchThreadsPerFrame() {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, cores / std::max(1, FLAGS_threads));
}

}  // namespace posesynth

#pragma once

// The flags of the programs that estimate poses on a split of a BOP dataset
// with a trained forest (posesynth_estimate, posesynth_ablate,
// posesynth_probe_energy): one name per concept, whichever program reads it.

#include <gflags/gflags.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app_flags.h"
#include "forest_flags.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/io/bop_dataset.h"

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

// The objects a program judges against the truth: --objects, or every
// object of the forest (which must know them all), with the models the
// energies render and the error measures of their evaluation models.
struct JudgedObjects {
  std::vector<int> obj_ids;
  std::map<int, ObjectModel> models;
  std::map<int, std::unique_ptr<PoseErrors>> errors;
};
inline JudgedObjects LoadJudgedObjects(const BopDataset& dataset,
                                       const Forest& forest) {
  JudgedObjects objects;
  objects.obj_ids = ParseIdList("objects", FLAGS_objects);
  if (objects.obj_ids.empty()) {
    for (const ForestObject& object : forest.objects()) {
      objects.obj_ids.push_back(object.obj_id);
    }
  }
  CheckForestKnows(forest, FLAGS_forest, objects.obj_ids);
  for (const int obj_id : objects.obj_ids) {
    objects.models[obj_id] = dataset.LoadModel(obj_id);
    objects.errors[obj_id] =
        std::make_unique<PoseErrors>(dataset.LoadEvalModel(obj_id));
  }
  return objects;
}

// The torch threads of each frame's network when --threads frames run in
// parallel: the cores shared among them, at least one.
inline int TorchThreadsPerFrame() {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, cores / std::max(1, FLAGS_threads));
}

}  // namespace posesynth

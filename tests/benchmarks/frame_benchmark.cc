// A whole 640x480 frame of the 8 LM-O objects as posesynth_estimate runs
// it: the shipped bundle models/lmo (its forest, models and settings:
// Brachmann's energy, 210 hypotheses, 25 refined by inliers), on a table
// generated from the LM-O models into the build directory on first use.
// BM_Frame is the frame's wall time on 1 and 2 threads (EstimateDataset:
// the forest, then the objects shared out to the threads), with each
// stage's seconds summed over the frame's objects and the peak resident
// memory; BM_Forest is the forest's prediction alone.
//
//   build/tests/frame_benchmark --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
//       --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "peak_memory.h"
#include "posesynth/bundle/model_bundle.h"
#include "posesynth/energy/energy_factory.h"
#include "posesynth/estimate/dataset_estimation.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/render_allocator.h"
#include "posesynth/synth/dataset_generator.h"

namespace posesynth {
namespace {

const std::string kRoot = POSESYNTH_BINARY_DIR "/frame_benchmark_dataset";
const std::string kBundle = POSESYNTH_TEST_DATA_DIR "/../../models/lmo";

// The bundle, its forest and models, and one generated table.
struct FrameSetup {
  FrameSetup()
      : bundle(ModelBundle::Load(kBundle)),
        forest(Forest::Load(bundle.ForestPath())) {
    if (!std::filesystem::exists(kRoot + "/test")) {
      GeneratorConfig config;
      config.models_root = POSESYNTH_TEST_DATA_DIR "/../../data/lmo";
      config.obj_ids = bundle.ObjectIds();
      config.max_render_triangles = 20000;
      config.num_scenes = 1;
      config.images_per_scene = 1;
      GenerateTestSplit(config, kRoot, Rng(5));
    }
    dataset = std::make_unique<BopDataset>(kRoot);
    const BopDataset bundle_models(bundle.ModelsRoot());
    for (const int obj_id : bundle.ObjectIds()) {
      models.emplace(obj_id, bundle_models.LoadModel(obj_id));
    }
    frames = ListFrames(*dataset, "test");
  }

  ModelBundle bundle;
  Forest forest;
  std::unique_ptr<BopDataset> dataset;
  std::map<int, ObjectModel> models;
  std::vector<FrameToRun> frames;
};

const FrameSetup& Setup() {
  static const FrameSetup setup;
  return setup;
}

void BM_Frame(benchmark::State& state) {
  ConfigureAllocatorForRendering();
  const FrameSetup& setup = Setup();
  DatasetRunInputs inputs;
  inputs.dataset = setup.dataset.get();
  inputs.forest = &setup.forest;
  inputs.models = &setup.models;
  inputs.num_threads = static_cast<int>(state.range(0));
  const auto make_thread = [&setup]() {
    EstimatorThread thread;
    thread.energies.push_back(
        MakeEnergy(setup.bundle.EnergyName(), setup.bundle.EnergyConfig()));
    thread.estimator = std::make_unique<PoseEstimator>(
        setup.bundle.EstimatorConfig(), *thread.energies.front());
    return thread;
  };
  double forest_s = 0, hypotheses_s = 0, scoring_s = 0, refinement_s = 0;
  int64_t renders = 0, instances = 0;
  for (auto _ : state) {
    const DatasetEstimates run =
        EstimateDataset(inputs, setup.frames, 1, make_thread);
    for (const InstanceEstimate& instance : run.instances) {
      hypotheses_s += instance.stats.hypotheses_s;
      scoring_s += instance.stats.scoring_s;
      refinement_s += instance.stats.refinement_s;
      renders += instance.stats.renders;
    }
    forest_s += run.instances.empty() ? 0.0 : run.instances.front().forest_s;
    instances = static_cast<int64_t>(run.instances.size());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["objects"] = static_cast<double>(instances);
  state.counters["forest_ms"] = 1e3 * forest_s / n;
  state.counters["hypotheses_ms"] = 1e3 * hypotheses_s / n;
  state.counters["scoring_ms"] = 1e3 * scoring_s / n;
  state.counters["refinement_ms"] = 1e3 * refinement_s / n;
  state.counters["renders"] = static_cast<double>(renders) / n;
  state.counters["peak_MiB"] = PeakResidentMiB();
}
BENCHMARK(BM_Frame)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(
    benchmark::kMillisecond);

void BM_Forest(benchmark::State& state) {
  const FrameSetup& setup = Setup();
  const FrameToRun& id = setup.frames.front();
  const Frame frame = setup.dataset->LoadFrame("test", id.scene_id, id.im_id);
  for (auto _ : state) {
    const ForestPrediction prediction = setup.forest.Predict(
        frame.rgb, frame.depth_mm, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(prediction.objects.size());
  }
  state.counters["trees"] = static_cast<double>(setup.forest.trees().size());
}
BENCHMARK(BM_Forest)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(
    benchmark::kMillisecond);

}  // namespace
}  // namespace posesynth

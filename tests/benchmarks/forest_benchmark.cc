// The forest of Brachmann et al. 2014 at the paper's size: training time and
// memory per million training pixels, prediction time for a 640x480
// frame with 3 trees on 1 and 2 threads, and what the probe smoothing and the
// neighbourhood consensus of configs/paper.flags add to each prediction. The
// data:
// a synthetic train and test split of LM-O objects 1 and 5
// (posesynth_generate's generator) at 640x480, generated into the working
// directory on first use.
//
//   build/tests/forest_benchmark --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

#include "peak_memory.h"
#include "posesynth/forest/forest.h"
#include "posesynth/forest/forest_training_data.h"
#include "posesynth/synth/dataset_generator.h"

namespace posesynth {
namespace {

// Generated on the first run, in the build directory (never in the source
// tree, whatever the working directory), and reused.
const std::string kRoot = POSESYNTH_BINARY_DIR "/forest_benchmark_dataset";

const BopDataset& Dataset() {
  static const std::unique_ptr<BopDataset> dataset = [] {
    if (!std::filesystem::exists(kRoot + "/test")) {
      GeneratorConfig config;
      config.models_root = POSESYNTH_TEST_DATA_DIR "/../../data/lmo";
      config.obj_ids = {1, 5};
      config.distractor_roots = {POSESYNTH_TEST_DATA_DIR
                                 "/../../data/lm_extra"};
      config.max_render_triangles = 20000;
      config.images_per_scene = 12;
      GenerateTrainSplit(config, kRoot, Rng(1));
      config.num_scenes = 1;
      config.images_per_scene = 2;
      GenerateTestSplit(config, kRoot, Rng(2));
    }
    return std::make_unique<BopDataset>(kRoot);
  }();
  return *dataset;
}

const TrainingSet& Training() {
  static const TrainingSet set = [] {
    TrainingDataOptions options;
    options.obj_ids = {1, 5};
    options.max_render_triangles = 20000;
    options.show_progress = false;
    return BuildTrainingSet(Dataset(), options, Rng(3));
  }();
  return set;
}

// The paper's forest (ForestParameters' defaults), trained by the training
// benchmark and reused by the prediction benchmark.
std::unique_ptr<Forest>& PaperForest() {
  static std::unique_ptr<Forest> forest;
  return forest;
}

void BM_TrainPaperForest(benchmark::State& state) {
  const TrainingSet& set = Training();
  const double before_mib = PeakResidentMiB();
  for (auto _ : state) {
    PaperForest() = std::make_unique<Forest>(Forest::Train(
        set, ForestParameters(), 1, static_cast<int>(state.range(0)), false));
  }
  const double million = set.pixels.size() / 1e6;
  state.counters["pixels"] = static_cast<double>(set.pixels.size());
  state.counters["s_per_Mpx"] =
      PaperForest()->training_statistics().seconds / million;
  state.counters["peak_MiB"] = PeakResidentMiB();
  state.counters["train_MiB_per_Mpx"] =
      (PeakResidentMiB() - before_mib) / million;
  state.counters["leaves_tree0"] =
      PaperForest()->training_statistics().trees[0].num_leaves;
  state.counters["max_depth_tree0"] =
      PaperForest()->training_statistics().trees[0].max_leaf_depth;
}
BENCHMARK(BM_TrainPaperForest)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);

// Args: threads, and the radius of the neighbourhood consensus (0: off; 5:
// configs/paper.flags' 5 px, 30 mm, p >= 0.3).
void BM_Predict640x480(benchmark::State& state) {
  if (!PaperForest()) {
    PaperForest() = std::make_unique<Forest>(
        Forest::Train(Training(), ForestParameters(), 1, 0, false));
  }
  Forest forest = *PaperForest();
  NeighbourhoodConsensus consensus;
  consensus.radius_px = static_cast<int>(state.range(1));
  consensus.inlier_mm = 30.0f;
  consensus.min_probability = 0.3f;
  forest.set_neighbourhood_consensus(consensus);
  const int scene_id = Dataset().SceneIds("test").front();
  const Frame frame = Dataset().LoadFrame(
      "test", scene_id, Dataset().ImageIds("test", scene_id).front());
  for (auto _ : state) {
    const ForestPrediction prediction = forest.Predict(
        frame.rgb, frame.depth_mm, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(prediction.objects.size());
  }
  state.counters["trees"] = forest.trees().size();
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["consensus_px"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_Predict640x480)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 5})
    ->Args({2, 5})
    ->Unit(benchmark::kMillisecond);

// The images a 640x480 frame's probes read: unfiltered (Arg 0) or with the
// colour blurred by sigma 2 px and the depth median-filtered over 5x5 px
// (Arg 1), as Forest::Predict builds them.
void BM_FeatureImage640x480(benchmark::State& state) {
  const int scene_id = Dataset().SceneIds("test").front();
  const Frame frame = Dataset().LoadFrame(
      "test", scene_id, Dataset().ImageIds("test", scene_id).front());
  ProbeSmoothing smoothing;
  if (state.range(0) != 0) {
    smoothing.color_sigma_px = 2.0;
    smoothing.depth_median_px = 5;
  }
  for (auto _ : state) {
    const FeatureImage image(frame.rgb, frame.depth_mm, smoothing);
    benchmark::DoNotOptimize(image.width());
  }
  state.counters["smoothing"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_FeatureImage640x480)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace posesynth

// Generator throughput: images per second of the train and test splits at
// 640x480 with the full LM-O meshes, noise on. Each iteration writes a whole
// dataset (meshes loaded and uploaded once per run), so the per-image cost
// is the difference between the rows with 9 and with 1 images:
//   (9 - 1) / (time_9 - time_1).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "posesynth/render/render_allocator.h"
#include "posesynth/synth/dataset_generator.h"

namespace posesynth {
namespace {

GeneratorConfig BenchmarkConfig(int images) {
  GeneratorConfig config;
  const std::string data = POSESYNTH_TEST_DATA_DIR "/../../data";
  config.models_root = data + "/lmo";
  config.distractor_roots = {data + "/lm_extra"};
  config.camera = KinectCamera(640, 480);
  config.num_scenes = 1;
  config.images_per_scene = images;
  return config;
}

void BM_GenerateTestSplit(benchmark::State& state) {
  ConfigureAllocatorForRendering();  // as posesynth_generate renders
  const GeneratorConfig config =
      BenchmarkConfig(static_cast<int>(state.range(0)));
  const std::string root =
      (std::filesystem::temp_directory_path() / "posesynth_synth_benchmark")
          .string();
  for (auto _ : state) {
    GenerateTestSplit(config, root, Rng(1));
  }
  std::filesystem::remove_all(root);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_GenerateTestSplit)
    ->Arg(1)
    ->Arg(9)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

void BM_GenerateTrainSplit(benchmark::State& state) {
  ConfigureAllocatorForRendering();  // as posesynth_generate renders
  GeneratorConfig config = BenchmarkConfig(static_cast<int>(state.range(0)));
  config.obj_ids = {1};  // one target: images_per_scene images in total
  const std::string root =
      (std::filesystem::temp_directory_path() / "posesynth_synth_benchmark")
          .string();
  for (auto _ : state) {
    GenerateTrainSplit(config, root, Rng(1));
  }
  std::filesystem::remove_all(root);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_GenerateTrainSplit)
    ->Arg(1)
    ->Arg(9)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace posesynth

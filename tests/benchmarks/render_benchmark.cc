// Renders per second of the OSMesa renderer: a 100x100 window (the energies'
// cut-out, energy/window.h's ObjectWindow) and the full 640x480 image, for a
// real LM-O model (obj_000005, the watering can, 45,666 triangles) decimated
// to about 2k, 10k and 40k triangles, with one renderer in one thread or two
// renderers in two threads at once (items_per_second is the total); and the
// same window drawn by WindowRasterizer, which the energies use, at 100 and
// 128 px (Brachmann's window) and 200 px (inlier refinement's).
//
//   build/tests/render_benchmark --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
// and with LP_NUM_THREADS=0 in the environment (no llvmpipe threads).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <map>
#include <mutex>

#include "posesynth/energy/window.h"
#include "posesynth/io/mesh.h"
#include "posesynth/render/render_allocator.h"
#include "posesynth/render/renderer.h"
#include "posesynth/render/window_rasterizer.h"

namespace posesynth {
namespace {

constexpr double kDiameterMm = 201.404;  // models_info.json, obj 5

const Mesh& DecimatedModel(int max_triangles) {
  static std::mutex mutex;
  static std::map<int, Mesh> meshes;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = meshes.find(max_triangles);
  if (it == meshes.end()) {
    static const Mesh full = ReadMesh(POSESYNTH_TEST_DATA_DIR
                                      "/../../data/lmo/models/obj_000005.ply");
    it = meshes.emplace(max_triangles, Decimate(full, max_triangles)).first;
  }
  return it->second;
}

Camera LmoCamera() {
  return Camera(572.4114, 573.57043, 325.2611, 242.04899, 640, 480);
}

Pose BenchmarkPose() {
  return Pose(
      Eigen::AngleAxisd(2.2, Eigen::Vector3d(1.0, 0.4, -0.2).normalized())
          .toRotationMatrix(),
      Eigen::Vector3d(20.0, -15.0, 800.0));
}

// Renders as items, and the mesh's triangles and the object's pixels.
void SetRenderCounters(const Mesh& mesh, int object_px,
                       benchmark::State* state) {
  state->SetItemsProcessed(state->iterations());
  state->counters["triangles"] =
      benchmark::Counter(mesh.num_triangles(), benchmark::Counter::kAvgThreads);
  state->counters["object_px"] =
      benchmark::Counter(object_px, benchmark::Counter::kAvgThreads);
}

void RunRenders(benchmark::State& state, bool window_only) {
  // As the programs render (5x faster at 40k triangles than without).
  ConfigureAllocatorForRendering();
  const Mesh& mesh = DecimatedModel(static_cast<int>(state.range(0)));
  const Camera camera = LmoCamera();
  const Pose pose = BenchmarkPose();
  const RenderWindow window = ObjectWindow(camera, pose, kDiameterMm, 100);
  Renderer renderer(640, 480);
  const std::vector<RenderObject> objects = {{renderer.AddMesh(mesh), pose, 1}};
  auto render = [&] {
    return window_only ? renderer.RenderCrop(camera, objects, window)
                       : renderer.Render(camera, objects);
  };
  // The first draw compiles the shader variants.
  const int pixels = cv::countNonZero(render().label);
  for (auto _ : state) {
    RenderOutput out = render();
    benchmark::DoNotOptimize(out.depth_mm.data);
  }
  SetRenderCounters(mesh, pixels, &state);
}

void BM_RenderWindow100(benchmark::State& state) { RunRenders(state, true); }
void BM_RenderFull640x480(benchmark::State& state) { RunRenders(state, false); }

// WindowRasterizer in a window of state.range(1) px a side.
void BM_RasterizeWindow(benchmark::State& state) {
  const Mesh& mesh = DecimatedModel(static_cast<int>(state.range(0)));
  const Camera camera = LmoCamera();
  const Pose pose = BenchmarkPose();
  const RenderWindow window =
      ObjectWindow(camera, pose, kDiameterMm, static_cast<int>(state.range(1)));
  WindowRasterizer rasterizer(mesh);
  const int pixels =
      cv::countNonZero(rasterizer.Render(camera, pose, window).label);
  for (auto _ : state) {
    RenderOutput out = rasterizer.Render(camera, pose, window);
    benchmark::DoNotOptimize(out.depth_mm.data);
  }
  SetRenderCounters(mesh, pixels, &state);
  state.counters["culls_back_faces"] = benchmark::Counter(
      rasterizer.culls_back_faces(), benchmark::Counter::kAvgThreads);
}

BENCHMARK(BM_RasterizeWindow)
    ->ArgNames({"max_triangles", "window_px"})
    ->ArgsProduct({{2000, 10000, 40000}, {100, 128, 200}})
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderWindow100)
    ->ArgName("max_triangles")
    ->Arg(2000)
    ->Arg(10000)
    ->Arg(40000)
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFull640x480)
    ->ArgName("max_triangles")
    ->Arg(2000)
    ->Arg(10000)
    ->Arg(40000)
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace posesynth

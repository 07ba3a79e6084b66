// Speed of the BOP pose errors on a real LM-O model (obj 8, the drill):
// the full mesh of models/ against the models_eval/ mesh.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "posesynth/eval/pose_errors.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {
namespace {

const std::string kLmo = POSESYNTH_TEST_DATA_DIR "/../../data/lmo";

ObjectModel Model(bool full) {
  const BopDataset dataset(kLmo);
  return full ? dataset.LoadModel(8) : dataset.LoadEvalModel(8);
}

const Pose kTruth(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized())
                      .toRotationMatrix(),
                  Eigen::Vector3d(20, -30, 900));
// A near miss: 5 degrees about the object's y axis and 8 mm off.
const Pose kEstimate =
    Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(8, 0, 0)) * kTruth *
    Pose(Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d::UnitY())
             .toRotationMatrix(),
         Eigen::Vector3d::Zero());

void BM_BuildKdTree(benchmark::State& state) {
  const ObjectModel model = Model(state.range(0) == 1);
  for (auto _ : state) {
    PoseErrors errors(model);
    benchmark::DoNotOptimize(errors.num_vertices());
  }
  state.counters["vertices"] =
      static_cast<double>(model.mesh.vertices_mm.size());
}

template <typename Metric>
void RunMetric(benchmark::State& state, Metric metric) {
  const ObjectModel model = Model(state.range(0) == 1);
  const PoseErrors errors(model);
  double value = 0.0;
  for (auto _ : state) {
    value = metric(errors);
    benchmark::DoNotOptimize(value);
  }
  state.counters["vertices"] = errors.num_vertices();
  state.counters["error_mm"] = value;
}

void BM_AddS(benchmark::State& state) {
  RunMetric(state,
            [](const PoseErrors& e) { return e.AddsMm(kEstimate, kTruth); });
}
void BM_Add(benchmark::State& state) {
  RunMetric(state,
            [](const PoseErrors& e) { return e.AddMm(kEstimate, kTruth); });
}
void BM_Mssd(benchmark::State& state) {
  RunMetric(state,
            [](const PoseErrors& e) { return e.MssdMm(kEstimate, kTruth); });
}

// The same ADD-S without a tree: for every vertex in the ground-truth pose,
// a scan over all vertices in the estimated pose.
void BM_AddSBruteForce(benchmark::State& state) {
  const ObjectModel model = Model(state.range(0) == 1);
  std::vector<Eigen::Vector3d> truth, estimate;
  for (const auto& v : model.mesh.vertices_mm) {
    truth.push_back(kTruth * Eigen::Vector3d(v.cast<double>()));
    estimate.push_back(kEstimate * Eigen::Vector3d(v.cast<double>()));
  }
  double value = 0.0;
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& x : truth) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& y : estimate) {
        nearest = std::min(nearest, (x - y).squaredNorm());
      }
      sum += std::sqrt(nearest);
    }
    value = sum / truth.size();
    benchmark::DoNotOptimize(value);
  }
  state.counters["vertices"] = static_cast<double>(truth.size());
  state.counters["error_mm"] = value;
}

// Argument 1: the full models/ mesh; 0: the models_eval/ mesh.
BENCHMARK(BM_BuildKdTree)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AddS)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AddSBruteForce)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Add)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Mssd)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace posesynth

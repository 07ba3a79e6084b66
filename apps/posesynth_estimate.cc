// posesynth_estimate: estimates the 6D pose of every annotated instance of
// the chosen objects in a BOP dataset split with the forest of Brachmann et
// al. 2014, RANSAC hypotheses, an energy and a refinement scheme, and writes
// the BOP results CSV that posesynth_eval reads.
//
//   posesynth_estimate --flagfile=configs/paper.flags --dataset=/tmp/lmo
//       --split=test --forest=/tmp/forest.bin --output=/tmp/results.csv
//
// --shard=i --num_shards=n runs the i-th of n contiguous blocks of the
// frame list; the n CSVs (without their headers after the first)
// concatenate to the single-process CSV, since frame k draws from
// Rng(seed).Fork(k) whatever the shard and thread.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app_flags.h"
#include "dataset_flags.h"
#include "estimate_flags.h"
#include "forest_flags.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/core/parallel_for.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/core/rng.h"
#include "posesynth/energy/oracle_energy.h"
#include "posesynth/eval/evaluation.h"
#include "posesynth/eval/evaluation_summary.h"
#include "posesynth/eval/overlay.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_results.h"
#include "posesynth/io/image_io.h"
#include "posesynth/render/renderer.h"

DEFINE_string(output, "results.csv",
              "BOP results CSV; its stage timings go to <output>.timing.csv");
DEFINE_string(overlays, "",
              "directory for overlay PNGs (truth green, estimate blue)");
DEFINE_int32(shard, 0, "this process's block of the frame list");
DEFINE_int32(num_shards, 1, "blocks the frame list is split into");
DEFINE_int32(max_frames, 0, "use only the first N frames (0: all)");
DEFINE_bool(report_accuracy, true,
            "print percent correct (ADD/ADD-S < 10% of the diameter) per "
            "object and by occlusion bin against the split's ground truth");

namespace posesynth {
namespace {

struct FrameId {
  int scene_id = 0;
  int im_id = 0;
};

// What was estimated for one instance.
struct InstanceResult {
  PoseEstimate estimate;
  EstimateStats stats;
  double forest_s = 0.0;  // the frame's forest prediction
};

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t index = std::min(
      values.size() - 1, static_cast<size_t>(q * (values.size() - 1) + 0.5));
  return values[index];
}

cv::Mat Silhouette(Renderer& renderer, int mesh_id, const Camera& camera,
                   const Pose& pose) {
  const RenderOutput render = renderer.Render(camera, {{mesh_id, pose, 1}});
  return render.label != 0;
}

int Run() {
  if (FLAGS_dataset.empty() || FLAGS_forest.empty()) {
    throw Error("--dataset and --forest are required");
  }
  if (FLAGS_num_shards < 1 || FLAGS_shard < 0 ||
      FLAGS_shard >= FLAGS_num_shards || FLAGS_threads < 1) {
    throw Error("--shard must lie in [0, --num_shards) and --threads >= 1");
  }
  // llvmpipe renders on the calling thread; parallelism comes from --threads.
  setenv("LP_NUM_THREADS", "0", 0);

  const BopDataset dataset(FLAGS_dataset);
  const Forest forest = LoadForestWithFlags(FLAGS_forest);
  std::vector<int> obj_ids = ParseIdList("objects", FLAGS_objects);
  if (obj_ids.empty()) {
    for (const ForestObject& object : forest.objects()) {
      obj_ids.push_back(object.obj_id);
    }
  }
  const std::set<int> wanted(obj_ids.begin(), obj_ids.end());
  std::map<int, ObjectModel> models;
  for (int obj_id : obj_ids) models.emplace(obj_id, dataset.LoadModel(obj_id));
  CheckForestKnows(forest, FLAGS_forest, obj_ids);
  const EnergyFactoryConfig energy_config = EnergyConfigFromFlags();
  const PoseEstimatorConfig estimator_config = EstimatorConfigFromFlags();
  // --energy=oracle, a diagnostic: the truth's error as the energy
  // (OracleEnergy), the ceiling of every energy on the same search.
  const bool oracle = FLAGS_energy == "oracle";
  std::map<int, PoseErrors> truth_errors;
  if (oracle) {
    for (int obj_id : obj_ids) {
      truth_errors.emplace(obj_id, PoseErrors(dataset.LoadEvalModel(obj_id)));
    }
  }
  // Fail on bad settings before the long loop.
  if (!oracle) MakeEnergy(FLAGS_energy, energy_config);
  SearchEnergyFromFlags();
  MakeRefinementScheme(estimator_config.refinement_scheme,
                       estimator_config.refinement);

  std::vector<FrameId> frames;
  for (int scene_id : dataset.SceneIds(FLAGS_split)) {
    for (int im_id : dataset.ImageIds(FLAGS_split, scene_id)) {
      frames.push_back({scene_id, im_id});
    }
  }
  if (FLAGS_max_frames > 0 &&
      static_cast<int>(frames.size()) > FLAGS_max_frames) {
    frames.resize(FLAGS_max_frames);
  }
  const size_t begin = frames.size() * FLAGS_shard / FLAGS_num_shards;
  const size_t end = frames.size() * (FLAGS_shard + 1) / FLAGS_num_shards;
  LOG(INFO) << "posesynth_estimate: seed " << FLAGS_seed << ", energy "
            << FLAGS_energy
            << (FLAGS_search_energy.empty()
                    ? std::string()
                    : " (searching with " + FLAGS_search_energy + ")")
            << ", refinement " << FLAGS_refinement << ", frames " << begin
            << ".." << end << " of " << frames.size() << " (shard "
            << FLAGS_shard << "/" << FLAGS_num_shards << "), " << FLAGS_threads
            << " threads\n"
            << "configuration:\n"
            << gflags::CommandlineFlagsIntoString();

  std::vector<std::vector<InstanceResult>> results(end - begin);
  // Why an instance has no estimate (no hypothesis; counted wrong).
  std::vector<std::string> failures;
  std::mutex failures_mutex;
  ProgressBar progress(static_cast<int64_t>(end - begin), "estimating", "img");
  // Each thread's own energies, estimator and overlay renderer.
  struct ThreadState {
    std::unique_ptr<Energy> energy, search_energy;
    OracleEnergy* oracle = nullptr;  // energy, for --energy=oracle
    std::unique_ptr<PoseEstimator> estimator;
    std::unique_ptr<Renderer> overlay_renderer;
    std::map<int, int> overlay_meshes;
  };
  ParallelFor(end - begin, FLAGS_threads, [&]() -> ItemWorker {
    auto state = std::make_shared<ThreadState>();
    if (oracle) {
      auto truth_energy = std::make_unique<OracleEnergy>();
      state->oracle = truth_energy.get();
      state->energy = std::move(truth_energy);
    } else {
      state->energy = MakeEnergy(FLAGS_energy, energy_config);
    }
    state->search_energy = SearchEnergyFromFlags();
    state->estimator = std::make_unique<PoseEstimator>(
        estimator_config, *state->energy, state->search_energy.get());
    return [&, state](int64_t item) {
      PoseEstimator& estimator = *state->estimator;
      std::unique_ptr<Renderer>& overlay_renderer = state->overlay_renderer;
      std::map<int, int>& overlay_meshes = state->overlay_meshes;
      const size_t k = begin + static_cast<size_t>(item);
      const FrameId& id = frames[k];
      const Frame frame = dataset.LoadFrame(FLAGS_split, id.scene_id, id.im_id);
      if (frame.depth_mm.empty() || frame.rgb.empty()) {
        throw Error(dataset.ScenePath(FLAGS_split, id.scene_id) + " image " +
                    std::to_string(id.im_id) + ": needs rgb and depth");
      }
      const auto forest_start = std::chrono::steady_clock::now();
      const ForestPrediction prediction =
          forest.Predict(frame.rgb, frame.depth_mm, 1);
      const double forest_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                        forest_start)
              .count();
      Rng rng = Rng(FLAGS_seed).Fork(k);
      std::vector<InstanceResult>& frame_results = results[k - begin];
      cv::Mat overlay;
      for (size_t g = 0; g < frame.gt.size(); ++g) {
        const GroundTruthInstance& instance = frame.gt[g];
        if (!wanted.count(instance.obj_id)) continue;
        const ObjectModel& model = models.at(instance.obj_id);
        Observation observation;
        observation.camera = &frame.camera;
        observation.depth_mm = &frame.depth_mm;
        observation.prediction = &prediction.ForObject(instance.obj_id);
        observation.model = &model;
        InstanceResult result;
        result.forest_s = forest_s;
        if (state->oracle) {
          state->oracle->SetTruth(&truth_errors.at(instance.obj_id),
                                  instance.pose);
        }
        try {
          const EstimateResult estimate = estimator.Estimate(observation, rng);
          result.stats = estimate.stats;
          result.estimate.pose = estimate.estimate.pose;
          result.estimate.score = -estimate.estimate.energy;
        } catch (const Error& error) {
          std::lock_guard<std::mutex> lock(failures_mutex);
          failures.push_back("scene " + std::to_string(id.scene_id) +
                             " image " + std::to_string(id.im_id) + " object " +
                             std::to_string(instance.obj_id) + ": " +
                             error.what());
          continue;
        }
        result.estimate.scene_id = id.scene_id;
        result.estimate.im_id = id.im_id;
        result.estimate.obj_id = instance.obj_id;
        frame_results.push_back(result);
        if (!FLAGS_overlays.empty()) {
          if (!overlay_renderer) {
            overlay_renderer = std::make_unique<Renderer>(
                frame.camera.width(), frame.camera.height());
          }
          if (!overlay_meshes.count(instance.obj_id)) {
            overlay_meshes[instance.obj_id] =
                overlay_renderer->AddMesh(Decimate(model.mesh, 20000));
          }
          const int mesh_id = overlay_meshes[instance.obj_id];
          overlay =
              DrawPoseOverlay(overlay.empty() ? frame.rgb : overlay,
                              Silhouette(*overlay_renderer, mesh_id,
                                         frame.camera, instance.pose),
                              Silhouette(*overlay_renderer, mesh_id,
                                         frame.camera, result.estimate.pose));
        }
      }
      // BOP's time is per image: the forest plus every estimate in it.
      double image_s = forest_s;
      for (const InstanceResult& r : frame_results)
        image_s += r.stats.total_s();
      for (InstanceResult& r : frame_results) r.estimate.time_s = image_s;
      if (!overlay.empty()) {
        char name[64];
        std::snprintf(name, sizeof(name), "/%06d_%06d.png", id.scene_id,
                      id.im_id);
        WriteColorImage(FLAGS_overlays + name, overlay);
      }
      progress.Advance();
    };
  });

  std::vector<PoseEstimate> estimates;
  std::ostringstream timing;
  timing << "scene_id,im_id,obj_id,energy,forest_s,hypotheses_s,scoring_s,"
            "refinement_s,hypothesis_attempts,energy_evaluations,renders,"
            "search_evaluations,search_renders\n";
  std::vector<double> forest_s, hypotheses_s, scoring_s, refinement_s, total_s,
      evaluations;
  for (const std::vector<InstanceResult>& frame_results : results) {
    for (const InstanceResult& r : frame_results) {
      estimates.push_back(r.estimate);
      timing << r.estimate.scene_id << ',' << r.estimate.im_id << ','
             << r.estimate.obj_id << ',' << -r.estimate.score << ','
             << r.forest_s << ',' << r.stats.hypotheses_s << ','
             << r.stats.scoring_s << ',' << r.stats.refinement_s << ','
             << r.stats.hypothesis_attempts << ',' << r.stats.energy_evaluations
             << ',' << r.stats.renders << ',' << r.stats.search_evaluations
             << ',' << r.stats.search_renders << '\n';
      forest_s.push_back(r.forest_s);
      hypotheses_s.push_back(r.stats.hypotheses_s);
      scoring_s.push_back(r.stats.scoring_s);
      refinement_s.push_back(r.stats.refinement_s);
      total_s.push_back(r.forest_s + r.stats.total_s());
      evaluations.push_back(static_cast<double>(r.stats.energy_evaluations));
    }
  }
  WriteFileAtomically(FLAGS_output + ".timing.csv", timing.str());
  WriteBopResults(FLAGS_output, estimates);

  LOG(INFO) << estimates.size() << " estimates written to " << FLAGS_output
            << " (stage timings: " << FLAGS_output << ".timing.csv)";
  for (const std::string& failure : failures) {
    LOG(WARNING) << "no estimate: " << failure;
  }
  std::printf("%-26s %10s %10s\n", "per estimate", "median", "p90");
  auto row = [](const char* name, const std::vector<double>& v, double scale) {
    std::printf("%-26s %10.1f %10.1f\n", name, scale * Percentile(v, 0.5),
                scale * Percentile(v, 0.9));
  };
  row("forest (ms, per image)", forest_s, 1e3);
  row("hypotheses (ms)", hypotheses_s, 1e3);
  row("scoring (ms)", scoring_s, 1e3);
  row("refinement (ms)", refinement_s, 1e3);
  row("total (ms)", total_s, 1e3);
  row("energy evaluations", evaluations, 1.0);

  if (FLAGS_report_accuracy && estimates.empty() && failures.empty()) {
    // A shard, or frames, without an annotated instance of the objects.
    LOG(WARNING) << "no annotated instance of the objects in these frames: "
                    "no accuracy to report";
  } else if (FLAGS_report_accuracy) {
    // Percent correct per object and per 10% occlusion bin (Krull et al.
    // 2015, Sec. 4.1 and Fig. 5) over this run's frames, as posesynth_eval
    // reports it; an instance without estimate is wrong.
    EvaluationOptions options;
    options.split = FLAGS_split;
    options.obj_ids = obj_ids;
    for (size_t k = begin; k < end; ++k) {
      options.images.insert({frames[k].scene_id, frames[k].im_id});
    }
    const EvaluationSummary summary =
        Summarize(EvaluatePoseEstimates(dataset, estimates, options));
    std::printf("\n%s", FormatSummaryTable(summary).c_str());
  }
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_estimate",
      "posesynth_estimate --dataset=ROOT --forest=FILE [--split=test] "
      "[--energy=brachmann] [--refinement=inlier] [--output=results.csv]",
      argc, argv, [] {
        if (FLAGS_energy == "cnn") {
          // Frames run in parallel, each network with its share of the cores.
          const int cores =
              static_cast<int>(std::thread::hardware_concurrency());
          posesynth::ConfigureAllocatorForTorch(
              std::max(1, cores / std::max(1, FLAGS_threads)));
        }
        return posesynth::Run();
      });
}

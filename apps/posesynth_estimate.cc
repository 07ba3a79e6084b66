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
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app_flags.h"
#include "bundle_flags.h"
#include "dataset_flags.h"
#include "estimate_flags.h"
#include "forest_flags.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/oracle_energy.h"
#include "posesynth/estimate/dataset_estimation.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/estimate/estimation_timing.h"
#include "posesynth/eval/evaluation.h"
#include "posesynth/eval/evaluation_summary.h"
#include "posesynth/eval/overlay.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_results.h"
#include "posesynth/io/bop_targets.h"
#include "posesynth/io/image_io.h"
#include "posesynth/render/rasterizer_threads.h"
#include "posesynth/render/render_allocator.h"
#include "posesynth/render/renderer.h"

DEFINE_string(output, "results.csv",
              "BOP results CSV; its stage timings go to <output>.timing.csv");
DEFINE_string(overlays, "",
              "directory for overlay PNGs (truth green, estimate blue)");
DEFINE_int32(shard, 0, "this process's block of the frame list");
DEFINE_int32(num_shards, 1, "blocks the frame list is split into");
DEFINE_int32(max_frames, 0, "use only the first N frames (0: all)");
DEFINE_string(targets, "",
              "BOP test_targets_bop19.json: estimate only its targets (the "
              "first inst_count instances of each target object in each "
              "image it names), as the BOP Challenge asks");
DEFINE_bool(report_accuracy, true,
            "print percent correct (ADD/ADD-S < 10% of the diameter) per "
            "object and by occlusion bin against the split's ground truth");

namespace posesynth {
namespace {

cv::Mat Silhouette(Renderer& renderer, int mesh_id, const Camera& camera,
                   const Pose& pose) {
  const RenderOutput render = renderer.Render(camera, {{mesh_id, pose, 1}});
  return render.label != 0;
}

// Draws the frame's estimates (blue) over their truths (green) into
// <overlays>/<scene_id>_<im_id>.png, with the renderer of this thread.
class OverlayWriter {
 public:
  explicit OverlayWriter(const std::map<int, ObjectModel>& models)
      : models_(models) {}

  void Write(const Frame& frame,
             const std::vector<InstanceEstimate>& instances) {
    cv::Mat overlay;
    for (const InstanceEstimate& instance : instances) {
      if (!instance.estimated) continue;
      const int obj_id = instance.result.obj_id;
      if (!renderer_) {
        renderer_ = std::make_unique<Renderer>(frame.camera.width(),
                                               frame.camera.height());
      }
      if (!meshes_.count(obj_id)) {
        meshes_[obj_id] =
            renderer_->AddMesh(Decimate(models_.at(obj_id).mesh, 20000));
      }
      const int mesh_id = meshes_[obj_id];
      overlay = DrawPoseOverlay(
          overlay.empty() ? frame.rgb : overlay,
          Silhouette(*renderer_, mesh_id, frame.camera,
                     frame.gt[instance.gt_index].pose),
          Silhouette(*renderer_, mesh_id, frame.camera, instance.result.pose));
    }
    if (overlay.empty()) return;
    char name[64];
    std::snprintf(name, sizeof(name), "/%06d_%06d.png", frame.scene_id,
                  frame.im_id);
    WriteColorImage(FLAGS_overlays + name, overlay);
  }

 private:
  const std::map<int, ObjectModel>& models_;
  std::unique_ptr<Renderer> renderer_;
  std::map<int, int> meshes_;
};

int Run(const std::optional<ModelBundle>& bundle) {
  if (FLAGS_dataset.empty() || FLAGS_forest.empty()) {
    throw Error("--dataset and --forest (or --bundle) are required");
  }
  if (FLAGS_num_shards < 1 || FLAGS_shard < 0 ||
      FLAGS_shard >= FLAGS_num_shards || FLAGS_threads < 1) {
    throw Error("--shard must lie in [0, --num_shards) and --threads >= 1");
  }
  // Parallelism comes from --threads.
  RasterizeOnTheDrawingThread();

  const BopDataset dataset(FLAGS_dataset);
  const Forest forest = LoadForestWithFlags(FLAGS_forest);
  std::vector<int> obj_ids = ParseIdList("objects", FLAGS_objects);
  if (obj_ids.empty()) {
    for (const ForestObject& object : forest.objects()) {
      obj_ids.push_back(object.obj_id);
    }
  }
  // A bundle's objects are its own models (the dataset may have none).
  if (bundle) bundle->RequireObjects(obj_ids);
  const BopDataset models_root(bundle ? bundle->ModelsRoot() : FLAGS_dataset);
  std::map<int, ObjectModel> models;
  for (int obj_id : obj_ids) {
    models.emplace(obj_id, models_root.LoadModel(obj_id));
  }
  CheckForestKnows(forest, FLAGS_forest, obj_ids);
  const EnergyFactoryConfig energy_config = EnergyConfigFromFlags();
  const PoseEstimatorConfig estimator_config = EstimatorConfigFromFlags();
  // --energy=oracle, a diagnostic: the truth's error as the energy
  // (OracleEnergy), the ceiling of every energy on the same search.
  const bool oracle = FLAGS_energy == "oracle";
  if (oracle && FLAGS_consensus_weight != 0.0) {
    throw Error("--energy=oracle takes no --consensus_weight");
  }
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

  std::vector<FrameToRun> all_frames = ListFrames(
      dataset, FLAGS_split, FLAGS_targets.empty() ? FLAGS_max_frames : 0);
  if (!FLAGS_targets.empty()) {
    all_frames = SelectTargets(dataset, FLAGS_split, all_frames,
                               ReadBopTargets(FLAGS_targets), FLAGS_targets);
    if (FLAGS_max_frames > 0 &&
        static_cast<int>(all_frames.size()) > FLAGS_max_frames) {
      all_frames.resize(FLAGS_max_frames);
    }
  }
  const std::vector<FrameToRun> frames =
      ShardOfFrames(all_frames, FLAGS_shard, FLAGS_num_shards);
  const int64_t begin = frames.empty() ? 0 : frames.front().index;
  LOG(INFO) << "posesynth_estimate: seed " << FLAGS_seed << ", energy "
            << FLAGS_energy
            << (FLAGS_search_energy.empty()
                    ? std::string()
                    : " (searching with " + FLAGS_search_energy + ")")
            << ", refinement " << FLAGS_refinement << ", frames " << begin
            << ".." << begin + static_cast<int64_t>(frames.size()) << " of "
            << all_frames.size() << " (shard " << FLAGS_shard << "/"
            << FLAGS_num_shards << "), " << FLAGS_threads << " threads\n"
            << "configuration:\n"
            << gflags::CommandlineFlagsIntoString();

  const DatasetRunInputs inputs =
      RunInputsFromFlags(dataset, forest, models, "estimating");
  // Each thread's own energies, estimator and overlay renderer.
  const DatasetEstimates run =
      EstimateDataset(inputs, frames, FLAGS_seed, [&]() -> EstimatorThread {
        EstimatorThread thread;
        if (oracle) {
          auto truth_energy = std::make_unique<OracleEnergy>();
          OracleEnergy* judge = truth_energy.get();
          thread.before_instance = [&truth_errors,
                                    judge](const GroundTruthInstance& truth) {
            judge->SetTruth(&truth_errors.at(truth.obj_id), truth.pose);
          };
          thread.energies.push_back(std::move(truth_energy));
        } else {
          thread.energies.push_back(MakeEnergy(FLAGS_energy, energy_config));
        }
        Energy* search_energy = nullptr;
        if (std::unique_ptr<Energy> search = SearchEnergyFromFlags()) {
          search_energy = search.get();
          thread.energies.push_back(std::move(search));
        }
        thread.estimator = std::make_unique<PoseEstimator>(
            estimator_config, *thread.energies.front(), search_energy);
        if (!FLAGS_overlays.empty()) {
          auto overlays = std::make_shared<OverlayWriter>(models);
          thread.after_frame =
              [overlays](const Frame& frame,
                         const std::vector<InstanceEstimate>& instances) {
                overlays->Write(frame, instances);
              };
        }
        return thread;
      });

  const std::vector<PoseEstimate> estimates = run.Results();
  const std::vector<std::string> failures = run.Failures();
  WriteFileAtomically(FLAGS_output + ".timing.csv", TimingCsv(run.instances));
  WriteBopResults(FLAGS_output, estimates);

  LOG(INFO) << estimates.size() << " estimates written to " << FLAGS_output
            << " (stage timings: " << FLAGS_output << ".timing.csv)";
  for (const std::string& failure : failures) {
    LOG(WARNING) << "no estimate: " << failure;
  }
  std::printf("%s", TimingTable(SummarizeTiming(run.instances)).c_str());

  const std::string models_info = FLAGS_dataset + "/models/models_info.json";
  if (FLAGS_report_accuracy && estimates.empty() && failures.empty()) {
    // A shard, or frames, without an annotated instance of the objects.
    LOG(WARNING) << "no annotated instance of the objects in these frames: "
                    "no accuracy to report";
  } else if (FLAGS_report_accuracy && bundle &&
             !std::filesystem::is_regular_file(models_info)) {
    // The errors are measured on the dataset's own models_eval/ meshes.
    LOG(WARNING) << models_info
                 << " missing: no accuracy to report (the bundle's models "
                    "estimated; posesynth_eval needs the dataset's)";
  } else if (FLAGS_report_accuracy) {
    // Percent correct per object and per 10% occlusion bin (Krull et al.
    // 2015, Sec. 4.1 and Fig. 5) over this run's frames, as posesynth_eval
    // reports it; an instance without estimate is wrong.
    EvaluationOptions options;
    options.split = FLAGS_split;
    options.obj_ids = obj_ids;
    for (const FrameToRun& frame : frames) {
      options.images.insert({frame.scene_id, frame.im_id});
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
      "posesynth_estimate --dataset=ROOT (--bundle=BUNDLE | --forest=FILE) "
      "[--split=test] "
      "[--energy=brachmann] [--refinement=inlier] [--output=results.csv]",
      argc, argv, [] {
        const std::optional<posesynth::ModelBundle> bundle =
            posesynth::ApplyBundleFlags();
        // The energies render every pose they score.
        posesynth::ConfigureAllocatorForRendering();
        if (FLAGS_energy == "cnn") {
          // Frames run in parallel, each network with its share of the cores.
          posesynth::ConfigureAllocatorForTorch(
              posesynth::TorchThreadsPerFrame());
        }
        return posesynth::Run(bundle);
      });
}

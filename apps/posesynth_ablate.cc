// posesynth_ablate: every refinement scheme on the same frames and the same
// scored hypotheses (same seeds), for one energy, and one table: percent
// correct per object and on average, mean rotation and translation error,
// median seconds and energy evaluations per instance, and the failure
// analysis of Krull et al. 2015, Sec. 5: among wrong estimates, those with
// E(ground truth) < E(estimate) (failures of the optimiser) and the rest
// (failures of the energy).
//
//   posesynth_ablate --dataset=/tmp/lmo_synth --forest=f.bin
//       --energy=brachmann --ablate_output=/tmp/ablation   (one line)
// writes /tmp/ablation.csv, /tmp/ablation.json and /tmp/ablation_instances.csv.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app_flags.h"
#include "dataset_flags.h"
#include "estimate_flags.h"
#include "forest_flags.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/energy_factory.h"
#include "posesynth/estimate/ablation_summary.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/estimate/refinement_scheme_factory.h"
#include "posesynth/estimate/scheme_ablation.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/rasterizer_threads.h"
#include "posesynth/render/render_allocator.h"

DEFINE_string(ablate_schemes, "",
              "comma-separated refinement schemes; empty: every scheme");
DEFINE_int32(ablate_max_instances, 0, "instances used (0: all)");
DEFINE_string(ablate_output, "",
              "prefix of the .csv, .json and _instances.csv outputs; empty: "
              "print only");

namespace posesynth {
namespace {

int Run() {
  if (FLAGS_dataset.empty()) throw Error("--dataset is required");
  if (FLAGS_forest.empty()) throw Error("--forest is required");
  if (FLAGS_threads < 1) throw Error("--threads must be >= 1");
  RasterizeOnTheDrawingThread();
  const BopDataset dataset(FLAGS_dataset);
  std::vector<std::string> schemes = SplitList(FLAGS_ablate_schemes);
  if (schemes.empty()) schemes = RefinementSchemeNames();
  const RefinementConfig refinement = EstimatorConfigFromFlags().refinement;
  for (const std::string& scheme : schemes)
    MakeRefinementScheme(scheme, refinement);  // throws on an unknown name
  MakeEnergy(FLAGS_energy, EnergyConfigFromFlags());
  SearchEnergyFromFlags();

  LOG(INFO) << "posesynth_ablate: seed " << FLAGS_seed << ", energy "
            << FLAGS_energy << "\n"
            << gflags::CommandlineFlagsIntoString();

  const Forest forest = LoadForestWithFlags(FLAGS_forest);
  const JudgedObjects objects = LoadJudgedObjects(dataset, forest);
  const std::map<int, ObjectModel>& models = objects.models;
  const std::map<int, std::unique_ptr<PoseErrors>>& errors = objects.errors;

  // The instances, grouped by frame (the forest runs once per frame).
  const std::vector<FrameToRun> frames =
      SelectInstances(dataset, FLAGS_split, ListFrames(dataset, FLAGS_split),
                      objects.obj_ids, FLAGS_ablate_max_instances);
  if (frames.empty()) throw Error("no instance of the selected objects");
  int num_instances = 0;
  for (const FrameToRun& frame : frames)
    num_instances += static_cast<int>(frame.gt_indices->size());

  // records[frame][instance in the frame][scheme]
  std::vector<std::vector<std::vector<AblationRecord>>> records(frames.size());
  const DatasetRunInputs inputs = RunInputsFromFlags(
      dataset, forest, models, "ablating refinement schemes");
  // Each thread's own energies, estimator and schemes.
  struct ThreadState {
    std::unique_ptr<Energy> energy, search_energy;
    std::unique_ptr<PoseEstimator> estimator;
    std::vector<std::unique_ptr<RefinementScheme>> schemes;
  };
  RunFrames(inputs, frames, [&]() -> FrameWorker {
    auto state = std::make_shared<ThreadState>();
    state->energy = MakeEnergy(FLAGS_energy, EnergyConfigFromFlags());
    PoseEstimatorConfig config = EstimatorConfigFromFlags();
    config.refinement = refinement;
    state->search_energy = SearchEnergyFromFlags();
    state->estimator = std::make_unique<PoseEstimator>(
        config, *state->energy, state->search_energy.get());
    for (const std::string& scheme : schemes)
      state->schemes.push_back(MakeRefinementScheme(scheme, refinement));
    return [&, state](const PredictedFrame& predicted) {
      const Frame& frame = *predicted.frame;
      for (const int g : predicted.gt_indices) {
        const GroundTruthInstance& truth = frame.gt[g];
        records[predicted.position].push_back(AblateSchemes(
            *state->estimator, state->schemes, predicted.ObservationOf(g),
            truth.obj_id, truth.pose, *errors.at(truth.obj_id), FLAGS_seed,
            AblationInstanceKey(frame.scene_id, frame.im_id, g)));
      }
    };
  });

  std::vector<AblationRecord> all;
  for (const auto& per_frame : records)
    for (const auto& per_instance : per_frame)
      all.insert(all.end(), per_instance.begin(), per_instance.end());
  const std::vector<AblationRow> rows = SummariseAblation(all, schemes);
  std::printf("\n%d instances, %zu frames, energy %s\n%s", num_instances,
              frames.size(), FLAGS_energy.c_str(), AblationTable(rows).c_str());
  if (!FLAGS_ablate_output.empty()) {
    WriteFileAtomically(FLAGS_ablate_output + ".csv", AblationCsv(rows));
    WriteFileAtomically(FLAGS_ablate_output + ".json", AblationJson(rows));
    WriteFileAtomically(FLAGS_ablate_output + "_instances.csv",
                        AblationRecordsCsv(all));
    LOG(INFO) << "wrote " << FLAGS_ablate_output << ".csv, "
              << FLAGS_ablate_output << ".json, " << FLAGS_ablate_output
              << "_instances.csv";
  }
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_ablate",
      "runs every refinement scheme on the same hypotheses and prints the "
      "ablation table (see the file's header)",
      argc, argv, [] {
        // The energies render every pose they score.
        posesynth::ConfigureAllocatorForRendering();
        return posesynth::Run();
      });
}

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

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app_flags.h"
#include "dataset_flags.h"
#include "estimate_flags.h"
#include "forest_flags.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/core/parallel_for.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/core/rng.h"
#include "posesynth/energy/energy_factory.h"
#include "posesynth/estimate/ablation_summary.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/estimate/refinement_schemes.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"

DEFINE_string(ablate_schemes, "",
              "comma-separated refinement schemes; empty: every scheme");
DEFINE_int32(ablate_max_instances, 0, "instances used (0: all)");
DEFINE_string(ablate_output, "",
              "prefix of the .csv, .json and _instances.csv outputs; empty: "
              "print only");

namespace posesynth {
namespace {

// One annotated instance of a selected object.
struct Instance {
  int scene_id = 0;
  int im_id = 0;
  int gt_index = 0;
  int obj_id = 0;
};

int Run() {
  if (FLAGS_dataset.empty()) throw Error("--dataset is required");
  if (FLAGS_forest.empty()) throw Error("--forest is required");
  if (FLAGS_threads < 1) throw Error("--threads must be >= 1");
  const BopDataset dataset(FLAGS_dataset);
  std::vector<int> obj_ids = ParseIdList("objects", FLAGS_objects);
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
  if (obj_ids.empty()) {
    for (const ForestObject& object : forest.objects()) {
      obj_ids.push_back(object.obj_id);
    }
  }
  CheckForestKnows(forest, FLAGS_forest, obj_ids);
  std::map<int, ObjectModel> models, eval_models;
  std::map<int, std::unique_ptr<PoseErrors>> errors;
  for (const int obj_id : obj_ids) {
    models[obj_id] = dataset.LoadModel(obj_id);
    eval_models[obj_id] = dataset.LoadEvalModel(obj_id);
    errors[obj_id] = std::make_unique<PoseErrors>(eval_models[obj_id]);
  }

  // The instances, grouped by frame (the forest runs once per frame).
  std::vector<std::vector<Instance>> frames;
  int num_instances = 0;
  for (const int scene_id : dataset.SceneIds(FLAGS_split)) {
    for (const int im_id : dataset.ImageIds(FLAGS_split, scene_id)) {
      const Frame frame = dataset.LoadFrame(FLAGS_split, scene_id, im_id);
      std::vector<Instance> instances;
      for (int k = 0; k < static_cast<int>(frame.gt.size()); ++k) {
        const int obj_id = frame.gt[k].obj_id;
        if (std::find(obj_ids.begin(), obj_ids.end(), obj_id) == obj_ids.end())
          continue;
        if (FLAGS_ablate_max_instances > 0 &&
            num_instances >= FLAGS_ablate_max_instances)
          break;
        instances.push_back({scene_id, im_id, k, obj_id});
        ++num_instances;
      }
      if (!instances.empty()) frames.push_back(instances);
    }
  }
  if (num_instances == 0) throw Error("no instance of the selected objects");

  // records[instance number][scheme]
  std::vector<std::vector<AblationRecord>> records(num_instances);
  std::vector<int> first_instance(frames.size());
  for (size_t f = 1; f < frames.size(); ++f)
    first_instance[f] = first_instance[f - 1] + frames[f - 1].size();

  auto progress = std::make_unique<ProgressBar>(
      num_instances, "ablating refinement schemes", "instances");
  // Each thread's own energies, estimator and schemes.
  struct ThreadState {
    std::unique_ptr<Energy> energy, search_energy;
    std::unique_ptr<PoseEstimator> estimator;
    std::vector<std::unique_ptr<RefinementScheme>> schemes;
  };
  ParallelFor(
      static_cast<int64_t>(frames.size()), FLAGS_threads, [&]() -> ItemWorker {
        auto state = std::make_shared<ThreadState>();
        state->energy = MakeEnergy(FLAGS_energy, EnergyConfigFromFlags());
        PoseEstimatorConfig config = EstimatorConfigFromFlags();
        config.refinement = refinement;
        state->search_energy = SearchEnergyFromFlags();
        state->estimator = std::make_unique<PoseEstimator>(
            config, *state->energy, state->search_energy.get());
        for (const std::string& scheme : schemes)
          state->schemes.push_back(MakeRefinementScheme(scheme, refinement));
        return [&, state](int64_t item) {
          const size_t f = static_cast<size_t>(item);
          Energy* energy = state->energy.get();
          PoseEstimator& estimator = *state->estimator;
          const std::vector<std::unique_ptr<RefinementScheme>>& scheme_objects =
              state->schemes;
          const Instance& head = frames[f].front();
          const Frame frame =
              dataset.LoadFrame(FLAGS_split, head.scene_id, head.im_id);
          const ForestPrediction prediction =
              forest.Predict(frame.rgb, frame.depth_mm, 1);
          for (size_t k = 0; k < frames[f].size(); ++k) {
            const Instance& instance = frames[f][k];
            const int number = first_instance[f] + static_cast<int>(k);
            Observation observation;
            observation.camera = &frame.camera;
            observation.depth_mm = &frame.depth_mm;
            observation.prediction = &prediction.ForObject(instance.obj_id);
            observation.model = &models.at(instance.obj_id);
            const Pose& truth = frame.gt[instance.gt_index].pose;
            const PoseErrors& pose_errors = *errors.at(instance.obj_id);

            const uint64_t key =
                (static_cast<uint64_t>(instance.scene_id) << 40) |
                (static_cast<uint64_t>(instance.im_id) << 8) |
                static_cast<uint64_t>(instance.gt_index);
            Rng hypothesis_rng = Rng(FLAGS_seed).Fork(2 * key);
            EstimateStats hypothesis_stats;
            const std::vector<ScoredPose> hypotheses =
                estimator.ScoredHypotheses(observation, hypothesis_rng,
                                           &hypothesis_stats);
            const double truth_energy = energy->Evaluate(observation, truth);
            for (size_t s = 0; s < schemes.size(); ++s) {
              AblationRecord record;
              record.scheme = schemes[s];
              record.obj_id = instance.obj_id;
              record.truth_energy = truth_energy;
              EstimateStats stats = hypothesis_stats;
              Pose estimate;
              if (hypotheses.empty()) {
                record.estimate_energy =
                    energy->Evaluate(observation, estimate);
              } else {
                Rng scheme_rng = Rng(FLAGS_seed).Fork(2 * key + 1);
                const ScoredPose refined =
                    estimator.Refine(observation, hypotheses,
                                     *scheme_objects[s], scheme_rng, &stats);
                estimate = refined.pose;
                record.estimate_energy = refined.energy;
              }
              record.correct =
                  !hypotheses.empty() && pose_errors.IsCorrect(estimate, truth);
              record.rotation_error_deg =
                  PoseErrors::RotationErrorDeg(estimate, truth);
              record.translation_error_mm =
                  PoseErrors::TranslationErrorMm(estimate, truth);
              record.seconds = stats.total_s();
              record.energy_evaluations = stats.energy_evaluations;
              records[number].push_back(record);
            }
            progress->Advance();
          }
        };
      });
  progress.reset();  // its last line before the table

  std::vector<AblationRecord> all;
  for (const auto& per_instance : records)
    all.insert(all.end(), per_instance.begin(), per_instance.end());
  const std::vector<AblationRow> rows = SummariseAblation(all, schemes);
  std::printf("\n%d instances, %zu frames, energy %s\n%s", num_instances,
              frames.size(), FLAGS_energy.c_str(), AblationTable(rows).c_str());
  if (!FLAGS_ablate_output.empty()) {
    WriteFileAtomically(FLAGS_ablate_output + ".csv", AblationCsv(rows));
    WriteFileAtomically(FLAGS_ablate_output + ".json", AblationJson(rows));
    std::ostringstream instances;
    instances << "scheme,obj_id,correct,rotation_error_deg,translation_error_"
                 "mm,seconds,energy_evaluations,estimate_energy,truth_"
                 "energy\n";
    instances.precision(10);
    for (const AblationRecord& r : all) {
      instances << r.scheme << "," << r.obj_id << "," << r.correct << ","
                << r.rotation_error_deg << "," << r.translation_error_mm << ","
                << r.seconds << "," << r.energy_evaluations << ","
                << r.estimate_energy << "," << r.truth_energy << "\n";
    }
    WriteFileAtomically(FLAGS_ablate_output + "_instances.csv",
                        instances.str());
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
      argc, argv, [] { return posesynth::Run(); });
}

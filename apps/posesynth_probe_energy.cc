// posesynth_probe_energy: where an energy misses and why (EnergyProbeRecord).
// Two searches on the same forest prediction and the same RANSAC hypotheses,
// one by --energy (E_a) and one by --probe_reference_energy (E_b), and for
// each wrong estimate: the truth's energy against the estimate's, the truth's
// rank among the refined candidates, whether a correct hypothesis was there,
// and both energies along the path from the truth to the estimate; around
// the truth, both energies along the Ceres stage's six tangent axes,
// (--probe_depth_shift_px) with the observed depth moved towards and away
// from the camera, (--probe_channel_swaps, a CNN --energy) the learned
// energy along the axes with one input channel moved at a time, and
// (--probe_estimate_channel_swaps, a CNN --energy) which input channels make
// it prefer its wrong estimates to the truth.
//
//   posesynth_probe_energy --flagfile=configs/paper.flags --dataset=H
//       --split=test --forest=f.bin --energy=cnn --cnn_weights=w.pscnn
//       --probe_output=/tmp/probe   (one line)
// prints the tables (also in /tmp/probe.txt) and writes
// /tmp/probe_{instances,paths,profiles}.csv, /tmp/probe_profiles.png,
// /tmp/probe_paths.png and, with depth shifts, /tmp/probe_depth_shifts.csv,
// with channel swaps, /tmp/probe_channel_swaps.csv, with swaps at the
// estimates, /tmp/probe_estimate_swaps.csv.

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
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/energy/energy_factory.h"
#include "posesynth/energy/oracle_energy.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/estimate/energy_probe.h"
#include "posesynth/estimate/energy_probe_report.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/estimate/scheme_ablation.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/image_io.h"
#include "posesynth/render/rasterizer_threads.h"
#include "posesynth/render/render_allocator.h"

DEFINE_string(probe_reference_energy, "brachmann",
              "E_b, the energy the probed --energy is compared with");
DEFINE_int32(probe_max_instances, 0, "instances probed (0: all)");
DEFINE_int32(probe_path_points, 11, "poses on each path truth -> estimate");
DEFINE_int32(probe_profile_px, 10,
             "profiles around the truth at -N..N px of motion per axis "
             "(0: none)");
DEFINE_int32(probe_depth_shift_px, 0,
             "the truth's energies with the observed depth moved by -N..N "
             "depth pixels (0: none)");
DEFINE_bool(probe_channel_swaps, false,
            "the CNN --energy along the profiles with one input channel "
            "moved with the pose at a time, the others at the truth's");
DEFINE_bool(probe_estimate_channel_swaps, false,
            "the CNN --energy's networks between the truth and its "
            "estimate with one input channel swapped at a time");
DEFINE_double(probe_occlusion_split, 0.2,
              "the occlusion that splits the table's groups");
DEFINE_string(probe_output, "",
              "prefix of the .txt, _instances.csv, _paths.csv, "
              "_profiles.csv, _profiles.png and _paths.png outputs; empty: "
              "print only");

namespace posesynth {
namespace {

// -n, ..., n (none for n = 0): the offsets of a profile or of depth shifts.
std::vector<double> SymmetricOffsets(int n) {
  std::vector<double> offsets;
  for (int k = -n; n > 0 && k <= n; ++k) offsets.push_back(k);
  return offsets;
}

// --energy or --probe_reference_energy: a factory energy, or "oracle" (the
// diagnostic of the truth's own error, OracleEnergy, judged per instance).
std::unique_ptr<Energy> MakeProbeEnergy(const std::string& name) {
  if (name == "oracle") return std::make_unique<OracleEnergy>();
  return MakeEnergy(name, EnergyConfigFromFlags());
}

int Run() {
  if (FLAGS_dataset.empty()) throw Error("--dataset is required");
  if (FLAGS_forest.empty()) throw Error("--forest is required");
  if (FLAGS_threads < 1) throw Error("--threads must be >= 1");
  if (!FLAGS_search_energy.empty()) {
    throw Error(
        "--search_energy: the probe compares each energy's own search; "
        "leave it empty");
  }
  if (FLAGS_probe_path_points < 2)
    throw Error("--probe_path_points must be >= 2");
  if (FLAGS_probe_profile_px < 0)
    throw Error("--probe_profile_px must be >= 0");
  if (FLAGS_probe_depth_shift_px < 0)
    throw Error("--probe_depth_shift_px must be >= 0");
  if (!(FLAGS_probe_occlusion_split > 0.0 && FLAGS_probe_occlusion_split < 1.0))
    throw Error("--probe_occlusion_split must be in (0, 1)");
  RasterizeOnTheDrawingThread();
  const BopDataset dataset(FLAGS_dataset);
  const std::unique_ptr<Energy> probed = MakeProbeEnergy(FLAGS_energy);
  if (FLAGS_probe_channel_swaps && (FLAGS_probe_profile_px == 0 ||
                                    !dynamic_cast<CnnEnergy*>(probed.get()))) {
    throw Error(
        "--probe_channel_swaps needs a CNN --energy and --probe_profile_px > "
        "0");
  }
  if (FLAGS_probe_estimate_channel_swaps &&
      !dynamic_cast<CnnEnergy*>(probed.get())) {
    throw Error("--probe_estimate_channel_swaps needs a CNN --energy");
  }
  MakeProbeEnergy(FLAGS_probe_reference_energy);
  EnergyProbeOptions options;
  options.path_points = FLAGS_probe_path_points;
  options.profile_offsets_px = SymmetricOffsets(FLAGS_probe_profile_px);
  options.depth_shifts_px = SymmetricOffsets(FLAGS_probe_depth_shift_px);
  options.channel_swaps = FLAGS_probe_channel_swaps;
  options.estimate_channel_swaps = FLAGS_probe_estimate_channel_swaps;

  LOG(INFO) << "posesynth_probe_energy: seed " << FLAGS_seed << ", E_a "
            << FLAGS_energy << ", E_b " << FLAGS_probe_reference_energy << "\n"
            << gflags::CommandlineFlagsIntoString();

  const Forest forest = LoadForestWithFlags(FLAGS_forest);
  const JudgedObjects objects = LoadJudgedObjects(dataset, forest);
  const std::map<int, ObjectModel>& models = objects.models;
  const std::map<int, std::unique_ptr<PoseErrors>>& errors = objects.errors;
  const std::vector<FrameToRun> frames =
      SelectInstances(dataset, FLAGS_split, ListFrames(dataset, FLAGS_split),
                      objects.obj_ids, FLAGS_probe_max_instances);
  if (frames.empty()) throw Error("no instance of the selected objects");

  std::vector<std::vector<EnergyProbeRecord>> records(frames.size());
  const DatasetRunInputs inputs =
      RunInputsFromFlags(dataset, forest, models, "probing the energies");
  struct ThreadState {
    std::unique_ptr<Energy> energy_a, energy_b;
    std::unique_ptr<PoseEstimator> estimator_a, estimator_b;
  };
  RunFrames(inputs, frames, [&]() -> FrameWorker {
    auto state = std::make_shared<ThreadState>();
    state->energy_a = MakeProbeEnergy(FLAGS_energy);
    state->energy_b = MakeProbeEnergy(FLAGS_probe_reference_energy);
    state->estimator_a = std::make_unique<PoseEstimator>(
        EstimatorConfigFromFlags(), *state->energy_a);
    state->estimator_b = std::make_unique<PoseEstimator>(
        EstimatorConfigFromFlags(), *state->energy_b);
    return [&, state](const PredictedFrame& predicted) {
      const Frame& frame = *predicted.frame;
      for (const int g : predicted.gt_indices) {
        const GroundTruthInstance& truth = frame.gt[g];
        // The diagnostic energy (the truth's own error) judges this truth.
        for (Energy* energy : {state->energy_a.get(), state->energy_b.get()}) {
          if (auto* oracle = dynamic_cast<OracleEnergy*>(energy))
            oracle->SetTruth(errors.at(truth.obj_id).get(), truth.pose);
        }
        EnergyProbeRecord record =
            ProbeInstance(*state->estimator_a, *state->estimator_b,
                          predicted.ObservationOf(g), truth.pose,
                          *errors.at(truth.obj_id), options, FLAGS_seed,
                          AblationInstanceKey(frame.scene_id, frame.im_id, g));
        record.scene_id = frame.scene_id;
        record.im_id = frame.im_id;
        record.gt_index = g;
        record.obj_id = truth.obj_id;
        if (g < static_cast<int>(frame.gt_info.size()))
          record.visib_fract = frame.gt_info[g].visib_fract;
        records[predicted.position].push_back(std::move(record));
      }
    };
  });

  std::vector<EnergyProbeRecord> all;
  for (auto& per_frame : records)
    for (auto& record : per_frame) all.push_back(std::move(record));
  const std::string table =
      ProbeGroupTable(SummariseProbe(all, FLAGS_probe_occlusion_split),
                      FLAGS_energy, FLAGS_probe_reference_energy) +
      "\n" +
      (options.profile_offsets_px.empty()
           ? std::string()
           : ProbeProfileTable(all, options.profile_offsets_px, FLAGS_energy,
                               FLAGS_probe_reference_energy)) +
      (options.depth_shifts_px.empty()
           ? std::string()
           : "\n" + ProbeDepthShiftTable(all, options.depth_shifts_px,
                                         options.profile_offsets_px,
                                         FLAGS_energy,
                                         FLAGS_probe_reference_energy)) +
      (options.channel_swaps
           ? "\n" + ProbeChannelSwapTable(all, options.profile_offsets_px,
                                          FLAGS_energy)
           : std::string()) +
      (options.estimate_channel_swaps
           ? "\n" + ProbeEstimateSwapTable(all, FLAGS_energy)
           : std::string());
  std::printf("\n%zu instances, %zu frames, seed %llu\n%s", all.size(),
              frames.size(), static_cast<unsigned long long>(FLAGS_seed),
              table.c_str());
  if (!FLAGS_probe_output.empty()) {
    const std::string& out = FLAGS_probe_output;
    WriteFileAtomically(out + ".txt", table);
    WriteFileAtomically(out + "_instances.csv", ProbeInstancesCsv(all));
    WriteFileAtomically(out + "_paths.csv", ProbePathsCsv(all));
    WriteColorImage(
        out + "_paths.png",
        DrawProbePaths(all, FLAGS_energy, FLAGS_probe_reference_energy));
    if (!options.profile_offsets_px.empty()) {
      WriteFileAtomically(out + "_profiles.csv",
                          ProbeProfilesCsv(all, options.profile_offsets_px));
      WriteColorImage(
          out + "_profiles.png",
          DrawProbeProfiles(all, options.profile_offsets_px, FLAGS_energy,
                            FLAGS_probe_reference_energy));
    }
    if (!options.depth_shifts_px.empty()) {
      WriteFileAtomically(out + "_depth_shifts.csv",
                          ProbeDepthShiftsCsv(all, options.depth_shifts_px));
    }
    if (options.channel_swaps) {
      WriteFileAtomically(
          out + "_channel_swaps.csv",
          ProbeChannelSwapsCsv(all, options.profile_offsets_px));
    }
    if (options.estimate_channel_swaps) {
      WriteFileAtomically(out + "_estimate_swaps.csv",
                          ProbeEstimateSwapsCsv(all));
    }
    LOG(INFO) << "wrote " << out << ".txt, " << out << "_instances.csv, " << out
              << "_paths.csv, " << out << "_paths.png"
              << (options.profile_offsets_px.empty()
                      ? ""
                      : ", " + out + "_profiles.csv, " + out + "_profiles.png");
  }
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_probe_energy",
      "probes where an energy misses against a reference energy (see the "
      "file's header)",
      argc, argv, [] {
        posesynth::ConfigureAllocatorForRendering();
        return posesynth::Run();
      });
}

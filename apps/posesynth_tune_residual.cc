// posesynth_tune_residual: chooses, after training, the weight alpha of
// Brachmann's energy in posesynth's residual energy
//   E(H) = alpha E_B(H) + f(x, r(H); theta)
// by the accuracy of the whole inference on a validation split: the
// network f of --cnn_weights, each alpha of --residual_brachmann_weights,
// the same hypotheses for every alpha. Prints the table, writes it as CSV
// and writes f with the best alpha to --output_weights, for
// posesynth_estimate --energy=cnn (docs/cnn_energy.md, "The learned energy
// and Brachmann's as two experts"). Not in the paper.
//
//   posesynth_tune_residual --flagfile=configs/demo.flags --dataset=D/lmo
//       --split=cnn_val --forest=D/forest_lmo.bin --cnn_weights=f.pscnn
//       --output_weights=residual.pscnn

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "app_flags.h"
#include "dataset_flags.h"
#include "estimate_flags.h"
#include "forest_flags.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/rasterizer_threads.h"
#include "posesynth/render/render_allocator.h"
#include "posesynth/train/brachmann_weight_selection.h"

DEFINE_string(residual_brachmann_weights, "0,1,3,10,30,100,300,1000",
              "candidate alphas, comma-separated (ties go to the earlier)");
DEFINE_string(output_weights, "",
              "f with the chosen alpha (required); the table goes to "
              "<output_weights>.csv");
DEFINE_int32(max_frames, 0, "use only the first N frames (0: all)");

namespace posesynth {
namespace {

std::vector<double> ParseWeights(const std::string& text) {
  std::vector<double> weights;
  for (const std::string& item : SplitList(text)) {
    char* end = nullptr;
    errno = 0;
    const double weight = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || errno != 0 ||
        !std::isfinite(weight) || weight < 0.0) {
      throw Error("--residual_brachmann_weights: '" + item +
                  "' is not a finite number >= 0");
    }
    weights.push_back(weight);
  }
  if (weights.empty()) throw Error("--residual_brachmann_weights is empty");
  return weights;
}

int Run() {
  if (FLAGS_dataset.empty() || FLAGS_forest.empty() ||
      FLAGS_cnn_weights.empty() || FLAGS_output_weights.empty()) {
    throw Error(
        "--dataset, --forest, --cnn_weights and --output_weights are "
        "required");
  }
  if (FLAGS_threads < 1) throw Error("--threads must be >= 1");
  RasterizeOnTheDrawingThread();
  const std::vector<double> weights =
      ParseWeights(FLAGS_residual_brachmann_weights);
  EnergyNetwork network = EnergyNetwork::Load(FLAGS_cnn_weights);

  const BopDataset dataset(FLAGS_dataset);
  const Forest forest = LoadForestWithFlags(FLAGS_forest);
  std::vector<int> obj_ids = ParseIdList("objects", FLAGS_objects);
  if (obj_ids.empty()) {
    for (const ForestObject& object : forest.objects()) {
      obj_ids.push_back(object.obj_id);
    }
  }
  CheckForestKnows(forest, FLAGS_forest, obj_ids);
  std::map<int, ObjectModel> models;
  for (int obj_id : obj_ids) models.emplace(obj_id, dataset.LoadModel(obj_id));

  BrachmannWeightValidation validation;
  validation.inputs = RunInputsFromFlags(dataset, forest, models, "validating");
  validation.frames = ListFrames(dataset, FLAGS_split, FLAGS_max_frames);
  validation.seed = FLAGS_seed;
  validation.estimator = EstimatorConfigFromFlags();
  validation.energies = EnergyConfigFromFlags();
  validation.search_energy = FLAGS_search_energy;
  validation.evaluation.split = FLAGS_split;
  validation.evaluation.obj_ids = obj_ids;
  for (const FrameToRun& frame : validation.frames) {
    validation.evaluation.images.insert({frame.scene_id, frame.im_id});
  }
  LOG(INFO) << "posesynth_tune_residual: seed " << FLAGS_seed << ", "
            << weights.size() << " alphas on " << validation.frames.size()
            << " frames of " << FLAGS_dataset << " " << FLAGS_split
            << ", f from " << FLAGS_cnn_weights << "\nconfiguration:\n"
            << gflags::CommandlineFlagsIntoString();

  const std::vector<BrachmannWeightScore> scores =
      ScoreBrachmannWeights(weights, validation);
  const BrachmannWeightScore& best = scores[BestBrachmannWeight(scores)];
  std::printf("\n%s", BrachmannWeightTable(scores).c_str());
  WriteFileAtomically(FLAGS_output_weights + ".csv",
                      BrachmannWeightCsv(scores));

  network.SetBrachmannWeight(best.brachmann_weight);
  char chosen[256];
  std::snprintf(
      chosen, sizeof(chosen),
      "\nbrachmann_weight %g chosen by posesynth_tune_residual "
      "(%.2f%% of %d instances, %s split %s, seed %llu)",
      best.brachmann_weight, best.summary.all_instances.PercentCorrect(),
      best.summary.all_instances.num_instances, FLAGS_dataset.c_str(),
      FLAGS_split.c_str(), static_cast<unsigned long long>(FLAGS_seed));
  network.SetHeader(network.header().training_config + chosen,
                    network.header().seed);
  network.Save(FLAGS_output_weights);
  LOG(INFO) << "alpha " << best.brachmann_weight << ": wrote "
            << FLAGS_output_weights << " and " << FLAGS_output_weights
            << ".csv";
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_tune_residual",
      "posesynth_tune_residual --dataset=ROOT --split=VAL --forest=FILE "
      "--cnn_weights=F --output_weights=OUT [--residual_brachmann_weights="
      "0,1,3,...]",
      argc, argv, [] {
        // The energies render every pose they score; frames run in
        // parallel, each network with its share of the cores.
        posesynth::ConfigureAllocatorForRendering();
        posesynth::ConfigureAllocatorForTorch(
            posesynth::TorchThreadsPerFrame());
        return posesynth::Run();
      });
}

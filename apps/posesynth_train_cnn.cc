// posesynth_train_cnn: maximum-likelihood training of the CNN energy of
// Krull et al. 2015 (Sec. 3.4, 4.2) on one object, validated on another.
//
//   posesynth_train_cnn --flagfile=configs/small.flags
//       --cnn_train_dataset=out/lm_extra --cnn_train_split=occluded
//       --cnn_train_obj_ids=15 --cnn_val_dataset=out/lm_extra
//       --cnn_val_split=occluded --cnn_val_obj_ids=4
//       --cnn_forest=out/forest.bin --cnn_output_dir=out/cnn
// (scripts/paper_experiment.sh runs it with the rest of the experiment).
//
// Writes <output_dir>/cnn_weights.pscnn (the best weights on validation),
// cnn_initial_weights.pscnn (the same network before training: the chance
// baseline), checkpoint.pstrain (resumed when present), training_log.csv
// and .png. The inference that starts the chains and validates is the one
// posesynth_estimate runs, from the same flags (estimate_flags.h).
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include "app_flags.h"
#include "estimate_flags.h"
#include "forest_flags.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/estimate/dataset_estimation.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/rasterizer_threads.h"
#include "posesynth/train/inference_chain_start.h"
#include "posesynth/train/maximum_likelihood_trainer.h"
#include "posesynth/train/training_instance.h"
#include "posesynth/train/training_log.h"
#include "posesynth/train/training_object.h"
#include "posesynth/train/validation_set.h"

// The trainer's flags start from TrainerConfig, the one source of their
// defaults (defined, so initialised, before the flags); the proposal's
// sigmas, which TrainerConfig leaves at 0, are the program's. The paper's
// values and posesynth's choices are set in configs/.
namespace posesynth::flag_defaults {
const TrainerConfig kTrainer;
}  // namespace posesynth::flag_defaults

DEFINE_string(cnn_train_dataset, "", "BOP root of the training images");
DEFINE_string(cnn_train_split, "train", "split of the training images");
DEFINE_string(cnn_train_obj_ids, "15",
              "training objects (Sec. 4.2: one), comma-separated");
DEFINE_int32(cnn_train_max_images, 0, "training images used (0: all)");
DEFINE_string(cnn_val_dataset, "", "BOP root of the validation images");
DEFINE_string(cnn_val_split, "train", "split of the validation images");
DEFINE_string(cnn_val_obj_ids, "4", "validation objects, comma-separated");
DEFINE_int32(cnn_val_max_images, 100,
             "validation images, drawn at random (Sec. 4.2: 100); 0: all");
DEFINE_string(cnn_forest, "", "forest file that knows both objects");
DEFINE_string(cnn_output_dir, "", "where weights, checkpoint and log go");
DEFINE_int32(cnn_input_px, 100, "network input side (Sec. 3.3: 100)");
DEFINE_int32(cnn_conv1, 128, "C1 kernels");
DEFINE_int32(cnn_conv2, 128, "C2 kernels");
DEFINE_int32(cnn_conv3, 128, "C3 kernels");
DEFINE_int32(cnn_conv4, 256, "C4 kernels");
DEFINE_int32(cnn_fc1, 256, "F1 neurons");
DEFINE_int32(cnn_fc2, 256, "F2 neurons");
DEFINE_string(cnn_global_pool, "max",
              "how C4's maps become features: max over the image (Sec. 3.3) "
              "or mean (posesynth's; docs/cnn_energy.md)");
DEFINE_double(cnn_output_layer_scale, 1000.0,
              "initial last-layer weights multiplied by this (Sec. 4.2)");
DEFINE_double(cnn_brachmann_weight, 0.0,
              "alpha of posesynth's residual energy E = alpha E_B + f: the "
              "network learns a correction to Brachmann's energy (recorded in "
              "the weights; docs/cnn_energy.md); 0: the paper's energy, f");
DEFINE_int32(cnn_steps, posesynth::flag_defaults::kTrainer.num_steps,
             "SGD steps");
DEFINE_int32(cnn_average_from_step,
             posesynth::flag_defaults::kTrainer.average_from_step,
             "after this many steps, keep the mean of the weights of every "
             "later step, validate it and save it (posesynth's; "
             "docs/cnn_energy_probe.md); -1: the weights themselves (the "
             "paper)");
DEFINE_int32(cnn_validation_interval,
             posesynth::flag_defaults::kTrainer.validation_interval,
             "validate after every n steps");
DEFINE_int32(cnn_rate_cycle_steps,
             posesynth::flag_defaults::kTrainer.schedule.steps_per_cycle,
             "steps per learning-rate cycle t (Sec. 4.2: 5, one validation)");
DEFINE_string(cnn_step_rule, "sgd",
              "sgd (Sec. 4.2) or layer_normalized (each layer moves by "
              "rate x its norm; posesynth's)");
DEFINE_double(cnn_depth_clip_diameters, 0.0,
              "0: depth channels in mm (Sec. 3.3); > 0: in object diameters, "
              "clipped to +-this (posesynth's)");
DEFINE_int32(cnn_input_supersampling, 1,
             "1: each input pixel samples one image pixel (Sec. 3.3); k > 1: "
             "the mean of k x k samples (posesynth's, a smoother energy)");
DEFINE_double(cnn_gamma0, posesynth::flag_defaults::kTrainer.schedule.gamma0,
              "gamma_0 of the rate schedule (Sec. 4.2)");
DEFINE_double(cnn_lambda, posesynth::flag_defaults::kTrainer.schedule.lambda,
              "lambda of the rate schedule (Sec. 4.2)");
DEFINE_double(cnn_learning_rate_scale,
              posesynth::flag_defaults::kTrainer.schedule.scale,
              "step = scale * gamma_t * gradient (the paper: proportional)");
DEFINE_int32(cnn_truth_spread_count,
             posesynth::flag_defaults::kTrainer.truth_spread.count,
             "poses that stand for the truth: H_gt and count - 1 draws "
             "around it (1: the paper; posesynth's TruthSpread)");
DEFINE_double(
    cnn_truth_spread_rotation_rad,
    posesynth::flag_defaults::kTrainer.truth_spread.sigmas.rotation_rad,
    "rotation sigma of the truth's spread");
DEFINE_double(
    cnn_truth_spread_translation_mm,
    posesynth::flag_defaults::kTrainer.truth_spread.sigmas.translation_mm,
    "translation sigma of the truth's spread");
DEFINE_int32(cnn_search_negatives,
             posesynth::flag_defaults::kTrainer.search_negatives,
             "the search's wrong poses (the refined estimate, then the "
             "hypotheses by energy) added per step as negatives of the "
             "truth's likelihood among them (posesynth's; docs/cnn_energy.md); "
             "0: the paper's chain samples only");
DEFINE_int32(cnn_search_positives,
             posesynth::flag_defaults::kTrainer.search_positives,
             "with --cnn_search_negatives: the search's correct poses (by "
             "the criterion) added per step as positives beside H_gt "
             "(posesynth's); 0: H_gt alone");
DEFINE_int32(cnn_near_pairs,
             posesynth::flag_defaults::kTrainer.near_ranking.pairs,
             "pairs of poses near the truth per step whose nearer pose is "
             "asked to have the lower energy (posesynth's, "
             "docs/cnn_energy_probe.md); 0: the paper's gradient only");
DEFINE_double(
    cnn_near_sigma_rotation_rad,
    posesynth::flag_defaults::kTrainer.near_ranking.sigmas.rotation_rad,
    "with --cnn_near_pairs: the farther pose's rotation sigma");
DEFINE_double(
    cnn_near_sigma_translation_mm,
    posesynth::flag_defaults::kTrainer.near_ranking.sigmas.translation_mm,
    "with --cnn_near_pairs: the farther pose's translation sigma");
DEFINE_double(cnn_near_sigma_px,
              posesynth::flag_defaults::kTrainer.near_ranking.sigma_px,
              "with --cnn_near_pairs: draw the farther pose at this many "
              "pixels of motion per tangent axis instead (0: the two sigmas "
              "above)");
DEFINE_int32(cnn_depth_pairs,
             posesynth::flag_defaults::kTrainer.depth_ranking.pairs,
             "observations moved along the viewing rays per step against "
             "which the truth must score lower (posesynth's, "
             "docs/cnn_energy_probe.md); 0: none");
DEFINE_double(cnn_depth_max_shift_px,
              posesynth::flag_defaults::kTrainer.depth_ranking.max_shift_px,
              "with --cnn_depth_pairs: the largest shift, in depth pixels");
DEFINE_bool(cnn_depth_pairs_move_pose,
            posesynth::flag_defaults::kTrainer.depth_ranking.move_pose,
            "with --cnn_depth_pairs: move the pose along the camera's z "
            "axis instead of the observed depth");
DEFINE_double(cnn_depth_weight,
              posesynth::flag_defaults::kTrainer.depth_ranking.weight,
              "with --cnn_depth_pairs: the term's weight");
DEFINE_double(cnn_near_weight,
              posesynth::flag_defaults::kTrainer.near_ranking.weight,
              "with --cnn_near_pairs: the ranking term's weight");
DEFINE_int32(cnn_metropolis_steps,
             posesynth::flag_defaults::kTrainer.metropolis.num_steps,
             "Metropolis steps (Sec. 3.4)");
DEFINE_int32(cnn_burn_in, posesynth::flag_defaults::kTrainer.metropolis.burn_in,
             "discarded first steps (Sec. 3.4)");
DEFINE_double(cnn_sigma_rotation_rad, 0.02, "proposal Euler-vector sigma");
DEFINE_double(cnn_sigma_translation_mm, 2.0, "proposal translation sigma");
DEFINE_double(cnn_target_acceptance,
              posesynth::flag_defaults::kTrainer.metropolis.target_acceptance,
              "in (0, 1): adapt the sigmas' scale during burn-in toward this "
              "acceptance; 0: fixed sigmas (the paper)");
DEFINE_int32(cnn_threads, 2, "torch threads");
DEFINE_uint64(cnn_seed, 1, "seed of initial weights and training");
DEFINE_double(cnn_probability_dropout, 0.0,
              "each training image's object probability set to 0 at a "
              "share u ~ U(0, this) of its pixels, drawn once (posesynth's, "
              "not in the paper; docs/cnn_energy_probe.md); 0: none");

namespace posesynth {
namespace {

int Run() {
  const GlobalPool global_pool = ParseGlobalPool(FLAGS_cnn_global_pool);
  if (FLAGS_cnn_train_dataset.empty() || FLAGS_cnn_val_dataset.empty() ||
      FLAGS_cnn_forest.empty() || FLAGS_cnn_output_dir.empty()) {
    throw Error(
        "--cnn_train_dataset, --cnn_val_dataset, --cnn_forest and "
        "--cnn_output_dir are required");
  }
  if (FLAGS_cnn_average_from_step < -1 ||
      FLAGS_cnn_average_from_step >= FLAGS_cnn_steps) {
    throw Error("--cnn_average_from_step=" +
                std::to_string(FLAGS_cnn_average_from_step) +
                ": the average must start before the last step (below "
                "--cnn_steps=" +
                std::to_string(FLAGS_cnn_steps) + "), or -1 for none");
  }
  if (!(FLAGS_cnn_probability_dropout >= 0.0 &&
        FLAGS_cnn_probability_dropout <= 1.0)) {
    throw Error("--cnn_probability_dropout must be in [0, 1]");
  }
  ConfigureAllocatorForTorch(FLAGS_cnn_threads);
  RasterizeOnTheDrawingThread();
  LOG(INFO) << "posesynth_train_cnn, seed " << FLAGS_cnn_seed
            << ", configuration:\n"
            << gflags::CommandlineFlagsIntoString();
  ::mkdir(FLAGS_cnn_output_dir.c_str(), 0755);
  const std::string out = FLAGS_cnn_output_dir + "/";

  const Forest forest = LoadForestWithFlags(FLAGS_cnn_forest);
  const BopDataset train_dataset(FLAGS_cnn_train_dataset);
  const BopDataset val_dataset(FLAGS_cnn_val_dataset);
  const std::map<int, TrainingObject> train_objects = LoadTrainingObjects(
      train_dataset, ParseIdList("cnn_train_obj_ids", FLAGS_cnn_train_obj_ids),
      "cnn_train_obj_ids");
  const std::vector<int> val_obj_ids =
      ParseIdList("cnn_val_obj_ids", FLAGS_cnn_val_obj_ids);
  std::map<int, ObjectModel> val_models;
  for (int obj_id : val_obj_ids) {
    val_models[obj_id] = val_dataset.LoadModel(obj_id);
  }
  std::vector<TrainingInstance> train_images = LoadTrainingInstances(
      train_dataset, FLAGS_cnn_train_split, FLAGS_cnn_train_max_images,
      train_objects, forest, "training images", "cnn_train_max_images");
  DropProbabilityPixels(train_images, FLAGS_cnn_probability_dropout,
                        Rng(FLAGS_cnn_seed).Fork(3).seed());
  // Sec. 4.2: validation on "100 randomly selected frames", drawn once.
  Rng validation_draw = Rng(FLAGS_cnn_seed).Fork(2);
  const ValidationSet val_set =
      DrawValidationSet(val_dataset, FLAGS_cnn_val_split, val_obj_ids,
                        FLAGS_cnn_val_max_images, validation_draw);
  LOG(INFO) << train_images.size() << " training instances, "
            << val_set.num_instances << " validation instances in "
            << val_set.frames.size() << " images";

  CnnArchitecture architecture;
  architecture.input_size_px = FLAGS_cnn_input_px;
  architecture.conv1 = FLAGS_cnn_conv1;
  architecture.conv2 = FLAGS_cnn_conv2;
  architecture.conv3 = FLAGS_cnn_conv3;
  architecture.conv4 = FLAGS_cnn_conv4;
  architecture.fc1 = FLAGS_cnn_fc1;
  architecture.fc2 = FLAGS_cnn_fc2;
  architecture.global_pool = global_pool;
  Rng init_rng = Rng(FLAGS_cnn_seed).Fork(0);
  auto network = std::make_shared<EnergyNetwork>(architecture, init_rng);
  network->ScaleOutputLayer(FLAGS_cnn_output_layer_scale);
  network->SetHeader(gflags::CommandlineFlagsIntoString(), FLAGS_cnn_seed);
  CnnInputEncoding encoding;
  encoding.depth_clip_diameters = FLAGS_cnn_depth_clip_diameters;
  encoding.supersampling = FLAGS_cnn_input_supersampling;
  try {
    encoding.Validate();
  } catch (const Error& error) {
    throw Error(std::string("--cnn_depth_clip_diameters or "
                            "--cnn_input_supersampling: ") +
                error.what());
  }
  network->SetInputEncoding(encoding);
  network->SetBrachmannWeight(FLAGS_cnn_brachmann_weight);
  LOG(INFO) << "network: " << architecture.ToString() << ", "
            << network->num_parameters() << " parameters, "
            << encoding.ToString() << ", energy "
            << (FLAGS_cnn_brachmann_weight > 0.0
                    ? std::to_string(FLAGS_cnn_brachmann_weight) + " E_B + f"
                    : std::string("f (the paper's)"));
  // The chance baseline: the same network before any step.
  network->Save(out + "cnn_initial_weights.pscnn");

  // The inference of posesynth_estimate --energy=cnn, from the same flags.
  CnnEnergy energy(network, EnergyConfigFromFlags().cnn);
  const std::unique_ptr<Energy> search_energy = SearchEnergyFromFlags();
  PoseEstimator estimator(EstimatorConfigFromFlags(), energy,
                          search_energy.get());

  const std::vector<TrainingExample> examples = MakeTrainingExamples(
      train_images, energy, FLAGS_cnn_brachmann_weight > 0.0);
  // Sec. 3.4: the chains start at the inference result with the current
  // weights, with the search's poses for --cnn_search_negatives and
  // --cnn_search_positives.
  InferenceChainStarts chain_starts(
      estimator, train_images, static_cast<size_t>(FLAGS_cnn_search_negatives),
      static_cast<size_t>(FLAGS_cnn_search_positives));
  // The validation runs the library's dataset runner with the current
  // weights (the forest predicts each frame again: nothing is kept between
  // validations) and is judged by eval, as posesynth_estimate's.
  DatasetRunInputs val_inputs;
  val_inputs.dataset = &val_dataset;
  val_inputs.split = FLAGS_cnn_val_split;
  val_inputs.forest = &forest;
  val_inputs.models = &val_models;
  val_inputs.progress_label = "validating";
  auto validator = [&]() {
    return ValidateOnSet(
        val_inputs, val_set, Rng(FLAGS_cnn_seed).Fork(1).seed(), [&]() {
          EstimatorThread thread;
          thread.estimator = std::make_unique<PoseEstimator>(
              EstimatorConfigFromFlags(), energy, search_energy.get());
          return thread;
        });
  };

  TrainerConfig config;
  config.metropolis.sigmas = {FLAGS_cnn_sigma_rotation_rad,
                              FLAGS_cnn_sigma_translation_mm};
  config.metropolis.num_steps = FLAGS_cnn_metropolis_steps;
  config.metropolis.burn_in = FLAGS_cnn_burn_in;
  config.metropolis.target_acceptance = FLAGS_cnn_target_acceptance;
  config.schedule.gamma0 = FLAGS_cnn_gamma0;
  config.schedule.lambda = FLAGS_cnn_lambda;
  config.schedule.scale = FLAGS_cnn_learning_rate_scale;
  config.schedule.steps_per_cycle = FLAGS_cnn_rate_cycle_steps;
  config.step_rule = ParseStepRule(FLAGS_cnn_step_rule);
  config.truth_spread.count = FLAGS_cnn_truth_spread_count;
  config.search_negatives = FLAGS_cnn_search_negatives;
  config.search_positives = FLAGS_cnn_search_positives;
  config.near_ranking.pairs = FLAGS_cnn_near_pairs;
  config.near_ranking.sigmas = {FLAGS_cnn_near_sigma_rotation_rad,
                                FLAGS_cnn_near_sigma_translation_mm};
  config.near_ranking.weight = FLAGS_cnn_near_weight;
  config.near_ranking.sigma_px = FLAGS_cnn_near_sigma_px;
  config.depth_ranking.pairs = FLAGS_cnn_depth_pairs;
  config.depth_ranking.max_shift_px = FLAGS_cnn_depth_max_shift_px;
  config.depth_ranking.weight = FLAGS_cnn_depth_weight;
  config.depth_ranking.move_pose = FLAGS_cnn_depth_pairs_move_pose;
  config.truth_spread.sigmas = {FLAGS_cnn_truth_spread_rotation_rad,
                                FLAGS_cnn_truth_spread_translation_mm};
  config.num_steps = FLAGS_cnn_steps;
  config.validation_interval = FLAGS_cnn_validation_interval;
  config.average_from_step = FLAGS_cnn_average_from_step;
  config.checkpoint_path = out + "checkpoint.pstrain";
  MaximumLikelihoodTrainer trainer(config, *network, examples,
                                   chain_starts.Initializer(), validator);

  // The trainer resumes from its checkpoint when there is one: say so, and
  // count the steps left.
  std::unique_ptr<ProgressBar> progress;
  const TrainingState state = trainer.Run(
      FLAGS_cnn_seed, -1,
      [&](const TrainingLogRow& row) {
        CHECK(progress) << "a training step before the trainer's start";
        progress->Advance();
        if (row.validation_accuracy < 0.0) return;
        // One line per validation: the accuracy and the learning's vital
        // signs (docs/cnn_energy.md), for a run followed from its log.
        double saturated = 0.0;
        for (double share : row.saturated_share) {
          saturated = std::max(saturated, share);
        }
        std::printf(
            "\nstep %d: validation %.1f %% of %d, E(H_gt) %.4g, mean E(H_k) "
            "%.4g, acceptance %.2f, most saturated layer %.3f\n",
            row.step + 1, row.validation_accuracy, row.validation_instances,
            row.energy_ground_truth, row.mean_sample_energy,
            row.acceptance_rate, saturated);
        std::fflush(stdout);
      },
      [&](int steps_done) {
        if (steps_done > 0) {
          LOG(INFO) << "resuming from " << config.checkpoint_path
                    << " after step " << steps_done;
        }
        progress = std::make_unique<ProgressBar>(
            std::max(0, FLAGS_cnn_steps - steps_done),
            "training the CNN energy", "steps");
      });
  WriteTrainingLogCsv(out + "training_log.csv", state.log);
  WriteTrainingLogPlot(out + "training_log.png", state.log);
  // With --cnn_average_from_step the final average; otherwise the best
  // weights on validation, or the final ones for a run that never validated
  // (fewer steps than --cnn_validation_interval).
  const bool validated = state.best_step >= 0;
  network->SetParameters(ResultParameters(state));
  network->Save(out + "cnn_weights.pscnn");
  char best[96];
  if (validated) {
    std::snprintf(best, sizeof(best), "%.1f %% (after step %d)",
                  state.best_accuracy, state.best_step);
  } else {
    std::snprintf(best, sizeof(best), "none: no validation ran");
  }

  const std::string what_was_saved =
      state.num_averaged > 0
          ? " (the mean of the last " + std::to_string(state.num_averaged) +
                " steps' weights)"
      : validated ? ""
                  : " (the final weights)";
  double acceptance = 0.0, seconds = 0.0;
  for (const TrainingLogRow& row : state.log) {
    acceptance += row.acceptance_rate / state.log.size();
    seconds += row.seconds;
  }
  std::printf(
      "\n%-28s %d\n%-28s %s\n%-28s %.3f\n%-28s %.1f\n%-28s %d\n%-28s %s%s\n",
      "steps", state.step, "best validation accuracy", best,
      "mean acceptance rate", acceptance, "seconds per step",
      state.log.empty() ? 0.0 : seconds / state.log.size(),
      "chains started at truth", chain_starts.num_started_at_truth(), "weights",
      (out + "cnn_weights.pscnn").c_str(), what_was_saved.c_str());
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_train_cnn",
      "Trains the CNN energy of Krull et al. 2015 by maximum likelihood.", argc,
      argv, [] { return posesynth::Run(); });
}

// posesynth_train_cnn: maximum-likelihood training of the CNN energy of
// Krull et al. 2015 (Sec. 3.4, 4.2) on one object, validated on another.
//
//   posesynth_train_cnn --flagfile=configs/small.flags
//       --cnn_train_dataset=out/lm_extra --cnn_train_split=occluded
//       --cnn_train_obj_id=15 --cnn_val_dataset=out/lm_extra
//       --cnn_val_split=occluded --cnn_val_obj_id=4
//       --cnn_forest=out/forest.bin --cnn_output_dir=out/cnn
// (scripts/paper_experiment.sh runs it with the rest of the experiment).
//
// Writes <output_dir>/cnn_weights.pscnn (the best weights on validation),
// checkpoint.pstrain (resumed when present), training_log.csv and .png.
#include <gflags/gflags.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <memory>

#include "app_flags.h"
#include "forest_flags.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/train/maximum_likelihood_trainer.h"
#include "posesynth/train/training_log.h"

DEFINE_string(cnn_train_dataset, "", "BOP root of the training images");
DEFINE_string(cnn_train_split, "train", "split of the training images");
DEFINE_int32(cnn_train_obj_id, 15, "the one training object");
DEFINE_int32(cnn_train_max_images, 0, "training images used (0: all)");
DEFINE_string(cnn_val_dataset, "", "BOP root of the validation images");
DEFINE_string(cnn_val_split, "train", "split of the validation images");
DEFINE_int32(cnn_val_obj_id, 4, "the validation object");
DEFINE_int32(cnn_val_max_images, 100, "validation images (Sec. 4.2: 100)");
DEFINE_string(cnn_forest, "", "forest file that knows both objects");
DEFINE_string(cnn_output_dir, "", "where weights, checkpoint and log go");
DEFINE_int32(cnn_input_px, 100, "network input side (Sec. 3.3: 100)");
DEFINE_int32(cnn_conv1, 128, "C1 kernels");
DEFINE_int32(cnn_conv2, 128, "C2 kernels");
DEFINE_int32(cnn_conv3, 128, "C3 kernels");
DEFINE_int32(cnn_conv4, 256, "C4 kernels");
DEFINE_int32(cnn_fc1, 256, "F1 neurons");
DEFINE_int32(cnn_fc2, 256, "F2 neurons");
DEFINE_double(cnn_output_layer_scale, 1000.0,
              "initial last-layer weights multiplied by this (Sec. 4.2)");
DEFINE_int32(cnn_steps, 100, "SGD steps");
DEFINE_int32(cnn_validation_interval, 5, "validate after every n steps");
DEFINE_double(cnn_gamma0, 10.0, "gamma_0 of the rate schedule (Sec. 4.2)");
DEFINE_double(cnn_lambda, 0.5, "lambda of the rate schedule (Sec. 4.2)");
DEFINE_double(cnn_learning_rate_scale, 1e-4,
              "step = scale * gamma_t * gradient (the paper: proportional)");
DEFINE_int32(cnn_metropolis_steps, 130, "Metropolis steps (Sec. 3.4)");
DEFINE_int32(cnn_burn_in, 30, "discarded first steps (Sec. 3.4)");
DEFINE_double(cnn_sigma_rotation_rad, 0.02, "proposal Euler-vector sigma");
DEFINE_double(cnn_sigma_translation_mm, 2.0, "proposal translation sigma");
DEFINE_double(cnn_target_acceptance, 0.0,
              "in (0, 1): adapt the sigmas' scale during burn-in toward this "
              "acceptance; 0: fixed sigmas (the paper)");
DEFINE_int32(cnn_num_hypotheses, 210, "RANSAC hypotheses of the inference");
DEFINE_string(cnn_refinement, "inlier", "refinement scheme of the inference");
DEFINE_int32(cnn_threads, 2, "torch threads");
DEFINE_uint64(cnn_seed, 1, "seed of initial weights and training");

namespace posesynth {
namespace {

struct StoredImage {
  Frame frame;
  ForestPrediction prediction;
  Pose truth;
  Observation observation;
};

// Every instance of obj_id in the split, with its forest prediction.
std::deque<StoredImage> LoadImages(const BopDataset& dataset,
                                   const std::string& split, int obj_id,
                                   int max_images, const ObjectModel& model,
                                   const Forest& forest,
                                   const std::string& label) {
  std::vector<std::pair<int, int>> ids;
  for (int scene : dataset.SceneIds(split))
    for (int image : dataset.ImageIds(split, scene))
      ids.push_back({scene, image});
  if (max_images > 0 && static_cast<int>(ids.size()) > max_images)
    ids.resize(max_images);
  std::deque<StoredImage> images;
  ProgressBar progress(static_cast<int64_t>(ids.size()), label, "img");
  for (const auto& [scene, image] : ids) {
    progress.Advance();
    Frame frame = dataset.LoadFrame(split, scene, image);
    for (const GroundTruthInstance& instance : frame.gt) {
      if (instance.obj_id != obj_id) continue;
      StoredImage& stored = images.emplace_back();
      stored.frame = frame;
      stored.prediction = forest.Predict(frame.rgb, frame.depth_mm);
      stored.truth = instance.pose;
      stored.observation = {&stored.frame.camera, &stored.frame.depth_mm,
                            &stored.prediction.ForObject(obj_id), &model};
      break;
    }
  }
  if (images.empty()) {
    throw Error(dataset.root() + "/" + split + ": no image of object " +
                std::to_string(obj_id));
  }
  return images;
}

int Run() {
  if (FLAGS_cnn_train_dataset.empty() || FLAGS_cnn_val_dataset.empty() ||
      FLAGS_cnn_forest.empty() || FLAGS_cnn_output_dir.empty()) {
    throw Error(
        "--cnn_train_dataset, --cnn_val_dataset, --cnn_forest and "
        "--cnn_output_dir are required");
  }
  ConfigureAllocatorForTorch(FLAGS_cnn_threads);
  std::cout << "posesynth_train_cnn, seed " << FLAGS_cnn_seed
            << ", configuration:\n"
            << gflags::CommandlineFlagsIntoString() << std::endl;
  ::mkdir(FLAGS_cnn_output_dir.c_str(), 0755);
  const std::string out = FLAGS_cnn_output_dir + "/";

  const Forest forest = LoadForestWithFlags(FLAGS_cnn_forest);
  const BopDataset train_dataset(FLAGS_cnn_train_dataset);
  const BopDataset val_dataset(FLAGS_cnn_val_dataset);
  const ObjectModel train_model =
      train_dataset.LoadModel(FLAGS_cnn_train_obj_id);
  const ObjectModel val_model = val_dataset.LoadModel(FLAGS_cnn_val_obj_id);
  const PoseErrors val_errors(val_dataset.LoadEvalModel(FLAGS_cnn_val_obj_id));
  const std::deque<StoredImage> train_images = LoadImages(
      train_dataset, FLAGS_cnn_train_split, FLAGS_cnn_train_obj_id,
      FLAGS_cnn_train_max_images, train_model, forest, "training images");
  const std::deque<StoredImage> val_images = LoadImages(
      val_dataset, FLAGS_cnn_val_split, FLAGS_cnn_val_obj_id,
      FLAGS_cnn_val_max_images, val_model, forest, "validation images");

  CnnArchitecture architecture;
  architecture.input_size_px = FLAGS_cnn_input_px;
  architecture.conv1 = FLAGS_cnn_conv1;
  architecture.conv2 = FLAGS_cnn_conv2;
  architecture.conv3 = FLAGS_cnn_conv3;
  architecture.conv4 = FLAGS_cnn_conv4;
  architecture.fc1 = FLAGS_cnn_fc1;
  architecture.fc2 = FLAGS_cnn_fc2;
  Rng init_rng = Rng(FLAGS_cnn_seed).Fork(0);
  auto network = std::make_shared<EnergyNetwork>(architecture, init_rng);
  network->ScaleOutputLayer(FLAGS_cnn_output_layer_scale);
  network->SetHeader(gflags::CommandlineFlagsIntoString(), FLAGS_cnn_seed);
  std::cout << "network: " << architecture.ToString() << ", "
            << network->num_parameters() << " parameters" << std::endl;

  CnnEnergy energy(network, CnnEnergyConfig());
  PoseEstimatorConfig estimator_config;
  estimator_config.hypotheses.num_hypotheses = FLAGS_cnn_num_hypotheses;
  estimator_config.hypotheses.max_attempts =
      std::max<int64_t>(estimator_config.hypotheses.max_attempts,
                        100LL * FLAGS_cnn_num_hypotheses);
  estimator_config.refinement_scheme = FLAGS_cnn_refinement;
  PoseEstimator estimator(estimator_config, energy);

  std::vector<TrainingExample> examples;
  for (const StoredImage& image : train_images) {
    examples.push_back(
        {image.truth, [&energy, &image](const std::vector<Pose>& poses) {
           return energy.MakeInput(image.observation, poses);
         }});
  }
  int failed_inferences = 0;
  // Sec. 3.4: the chain starts at the inference result with the current
  // weights; an image without any hypothesis starts at its ground truth.
  auto initializer = [&](int example, Rng& rng) {
    try {
      return estimator.Estimate(train_images[example].observation, rng)
          .estimate.pose;
    } catch (const Error&) {
      ++failed_inferences;
      return train_images[example].truth;
    }
  };
  auto validator = [&]() {
    int correct = 0;
    Rng validation_rng = Rng(FLAGS_cnn_seed).Fork(1);
    ProgressBar progress(static_cast<int64_t>(val_images.size()), "validating",
                         "img");
    for (size_t i = 0; i < val_images.size(); ++i, progress.Advance()) {
      Rng rng = validation_rng.Fork(i);
      try {
        const Pose estimate =
            estimator.Estimate(val_images[i].observation, rng).estimate.pose;
        correct += val_errors.IsCorrect(estimate, val_images[i].truth);
      } catch (const Error&) {
        // no hypothesis: counted as wrong
      }
    }
    return 100.0 * correct / val_images.size();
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
  config.schedule.steps_per_cycle = FLAGS_cnn_validation_interval;
  config.num_steps = FLAGS_cnn_steps;
  config.validation_interval = FLAGS_cnn_validation_interval;
  config.checkpoint_path = out + "checkpoint.pstrain";
  MaximumLikelihoodTrainer trainer(config, *network, examples, initializer,
                                   validator);

  // The trainer resumes from its checkpoint when there is one: say so, and
  // count the steps left.
  std::unique_ptr<ProgressBar> progress;
  const TrainingState state = trainer.Run(
      FLAGS_cnn_seed, -1, [&](const TrainingLogRow&) { progress->Advance(); },
      [&](int steps_done) {
        if (steps_done > 0) {
          std::cout << "resuming from " << config.checkpoint_path
                    << " after step " << steps_done << std::endl;
        }
        progress = std::make_unique<ProgressBar>(
            std::max(0, FLAGS_cnn_steps - steps_done),
            "training the CNN energy", "steps");
      });
  WriteTrainingLogCsv(out + "training_log.csv", state.log);
  WriteTrainingLogPlot(out + "training_log.png", state.log);
  // The best weights on validation; a run that never validated (fewer
  // steps than --cnn_validation_interval) keeps its final weights.
  const bool validated = state.best_step >= 0;
  network->SetParameters(validated ? state.best_parameters : state.parameters);
  network->Save(out + "cnn_weights.pscnn");
  char best[96];
  if (validated) {
    std::snprintf(best, sizeof(best), "%.1f %% (after step %d)",
                  state.best_accuracy, state.best_step);
  } else {
    std::snprintf(best, sizeof(best), "none: no validation ran");
  }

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
      "chains started at truth", failed_inferences, "weights",
      (out + "cnn_weights.pscnn").c_str(),
      validated ? "" : " (the final weights)");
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

#include "posesynth/train/maximum_likelihood_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

#include "posesynth/core/error.h"
#include "posesynth/core/quantile.h"
#include "posesynth/core/se3.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/eval/pose_errors.h"

namespace posesynth {
namespace {

// The running mean over n + 1 weight vectors from the mean of n, in place.
void AddToAverage(const std::vector<float>& parameters,
                  std::vector<float>& average, int& count) {
  ++count;
  if (count == 1) {
    average = parameters;
    return;
  }
  const float share = 1.0f / static_cast<float>(count);
  for (size_t i = 0; i < average.size(); ++i) {
    average[i] += (parameters[i] - average[i]) * share;
  }
}

bool SamePose(const Pose& a, const Pose& b) {
  return a.rotation() == b.rotation() &&
         a.translation_mm() == b.translation_mm();
}

// d softplus(e_near - e_far) / d e_near = sigmoid(e_near - e_far): the share
// of a ranking pair's weight on its nearer (+) and farther (-) energy.
double PairOrderWeight(double e_near, double e_far) {
  return 1.0 / (1.0 + std::exp(e_far - e_near));
}

// Where the chain ran against the truth (TrainingLogRow's chain_* fields).
void LogChainDistances(const Pose& truth, const Pose& start,
                       const std::vector<Pose>& samples, TrainingLogRow& row) {
  row.chain_start_rotation_deg = PoseErrors::RotationErrorDeg(start, truth);
  row.chain_start_translation_mm = PoseErrors::TranslationErrorMm(start, truth);
  if (samples.empty()) return;
  std::vector<double> rotations, translations;
  for (const Pose& sample : samples) {
    rotations.push_back(PoseErrors::RotationErrorDeg(sample, truth));
    translations.push_back(PoseErrors::TranslationErrorMm(sample, truth));
  }
  row.chain_rotation_deg = Quantile(rotations, 0.5);
  row.chain_translation_mm = Quantile(translations, 0.5);
}

bool FileExists(const std::string& path) { return std::ifstream(path).good(); }

std::string EngineState(Rng& rng) {
  std::ostringstream out;
  out << rng.engine();
  return out.str();
}

}  // namespace

StepRule ParseStepRule(const std::string& name) {
  if (name == "sgd") return StepRule::kSgd;
  if (name == "layer_normalized") return StepRule::kLayerNormalized;
  throw Error("unknown step rule '" + name +
              "' (known: sgd, layer_normalized)");
}

LikelihoodGradientBatch MakeLikelihoodGradientBatch(
    const Pose& ground_truth, const std::vector<Pose>& samples) {
  return MakeLikelihoodGradientBatch(std::vector<Pose>{ground_truth}, samples);
}

LikelihoodGradientBatch MakeLikelihoodGradientBatch(
    const std::vector<Pose>& positives, const std::vector<Pose>& samples) {
  if (samples.empty() || positives.empty()) {
    throw Error("MakeLikelihoodGradientBatch: no samples or no positives");
  }
  LikelihoodGradientBatch batch;
  for (const Pose& positive : positives) {
    batch.poses.push_back(positive);
    batch.weights.push_back(1.0 / static_cast<double>(positives.size()));
  }
  const double share = 1.0 / static_cast<double>(samples.size());
  for (size_t k = 0; k < samples.size(); ++k) {
    if (k > 0 && SamePose(samples[k], samples[k - 1])) {
      batch.weights.back() -= share;
      continue;
    }
    batch.poses.push_back(samples[k]);
    batch.weights.push_back(-share);
  }
  return batch;
}

LikelihoodGradientBatch MakeSearchLikelihoodBatch(
    const Pose& ground_truth, const std::vector<Pose>& wrong_candidates,
    const std::vector<double>& energies, double* truth_share) {
  return MakeSearchLikelihoodBatch(std::vector<Pose>{ground_truth},
                                   wrong_candidates, energies, truth_share);
}

LikelihoodGradientBatch MakeSearchLikelihoodBatch(
    const std::vector<Pose>& positives,
    const std::vector<Pose>& wrong_candidates,
    const std::vector<double>& energies, double* positive_share) {
  const size_t num_positives = positives.size();
  if (num_positives == 0 ||
      energies.size() != num_positives + wrong_candidates.size()) {
    throw Error(
        "MakeSearchLikelihoodBatch: " + std::to_string(energies.size()) +
        " energies for " + std::to_string(num_positives) + " positives and " +
        std::to_string(wrong_candidates.size()) + " wrong poses");
  }
  // exp(-E), shifted by the lowest energy so that no exp overflows.
  const double lowest = *std::min_element(energies.begin(), energies.end());
  std::vector<double> density(energies.size());
  for (size_t k = 0; k < energies.size(); ++k) {
    density[k] = std::exp(lowest - energies[k]);
  }
  const double positive_total =
      std::accumulate(density.begin(), density.begin() + num_positives, 0.0);
  const double total = std::accumulate(density.begin(), density.end(), 0.0);
  LikelihoodGradientBatch batch;
  for (size_t k = 0; k < num_positives; ++k) {
    batch.poses.push_back(positives[k]);
    // q_p - w_p; H_gt's q is 1 when the shifted densities of all the
    // positives underflow (a truth far above its search's poses).
    const double q = positive_total > 0.0 ? density[k] / positive_total
                                          : (k == 0 ? 1.0 : 0.0);
    batch.weights.push_back(q - density[k] / total);
  }
  for (size_t k = 0; k < wrong_candidates.size(); ++k) {
    batch.poses.push_back(wrong_candidates[k]);
    batch.weights.push_back(-density[num_positives + k] / total);
  }
  if (positive_share) *positive_share = positive_total / total;
  return batch;
}

MaximumLikelihoodTrainer::MaximumLikelihoodTrainer(
    const TrainerConfig& config, EnergyNetwork& network,
    std::vector<TrainingExample> examples, ChainInitializer initializer,
    Validator validator)
    : config_(config),
      network_(network),
      examples_(std::move(examples)),
      initializer_(std::move(initializer)),
      validator_(std::move(validator)),
      sampler_(config.metropolis) {
  config.schedule.Validate();
  if (examples_.empty()) throw Error("MaximumLikelihoodTrainer: no examples");
  if (config.average_from_step < -1 ||
      config.average_from_step >= config.num_steps) {
    throw Error(
        "MaximumLikelihoodTrainer: average_from_step " +
        std::to_string(config.average_from_step) +
        " must lie in [0, num_steps = " + std::to_string(config.num_steps) +
        "), or be -1 for no average");
  }
  if (config.search_negatives < 0 || config.search_positives < 0) {
    throw Error(
        "MaximumLikelihoodTrainer: search_negatives and search_positives "
        "must be >= 0");
  }
  if (config.near_ranking.pairs < 0 || !(config.near_ranking.weight >= 0.0) ||
      !(config.near_ranking.sigma_px >= 0.0)) {
    throw Error(
        "MaximumLikelihoodTrainer: near_ranking needs pairs >= 0, a weight "
        ">= 0 and sigma_px >= 0");
  }
  if (config.near_ranking.pairs > 0 && config.near_ranking.sigma_px > 0.0) {
    for (const TrainingExample& example : examples_) {
      if (!(example.pixel_tangent_steps.minCoeff() > 0.0)) {
        throw Error(
            "MaximumLikelihoodTrainer: near_ranking.sigma_px needs every "
            "example's pixel_tangent_steps");
      }
    }
  }
  if (config.depth_ranking.pairs < 0 || !(config.depth_ranking.weight >= 0.0) ||
      !(config.depth_ranking.max_shift_px > 0.0)) {
    throw Error(
        "MaximumLikelihoodTrainer: depth_ranking needs pairs >= 0, a weight "
        ">= 0 and max_shift_px > 0");
  }
  if (config.depth_ranking.pairs > 0) {
    for (const TrainingExample& example : examples_) {
      if ((!config.depth_ranking.move_pose && !example.make_shifted_input) ||
          !(example.pixel_tangent_steps[5] > 0.0)) {
        throw Error(
            "MaximumLikelihoodTrainer: depth_ranking needs every example's "
            "pixel_tangent_steps and, unless it moves the pose, "
            "make_shifted_input");
      }
    }
  }
  if (config.truth_spread.count < 1) {
    throw Error("MaximumLikelihoodTrainer: truth_spread.count must be >= 1");
  }
  if (config.num_steps < 0 || config.validation_interval <= 0) {
    throw Error(
        "MaximumLikelihoodTrainer: need num_steps >= 0 and "
        "validation_interval > 0");
  }
}

Pose DrawFarPose(const NearTruthRanking& ranking, const Pose& truth,
                 const Vector6d& pixel_tangent_steps, Rng& rng) {
  if (!(ranking.sigma_px > 0.0)) {
    return MetropolisProposal(ranking.sigmas).Propose(truth, rng);
  }
  if (!(pixel_tangent_steps.minCoeff() > 0.0)) {
    throw Error(
        "DrawFarPose: sigma_px needs the example's pixel_tangent_steps, got "
        "a step <= 0");
  }
  Vector6d u;
  for (int i = 0; i < kPoseTangentSize; ++i) {
    u[i] = rng.Gaussian(0.0, ranking.sigma_px);
  }
  const ScaledSo3R3Manifold manifold(pixel_tangent_steps);
  const PoseParameters x = PoseToParameters(truth);
  PoseParameters far;
  manifold.Plus(x.data(), u.data(), far.data());
  return PoseFromParameters(far.data());
}

LikelihoodGradientBatch MakeNearRankingBatch(const std::vector<Pose>& near,
                                             const std::vector<Pose>& far,
                                             const std::vector<double>& e_near,
                                             const std::vector<double>& e_far,
                                             double weight) {
  if (near.size() != far.size() || e_near.size() != near.size() ||
      e_far.size() != far.size()) {
    throw Error("MakeNearRankingBatch: pairs and energies differ in count");
  }
  LikelihoodGradientBatch batch;
  const double per_pair = near.empty() ? 0.0 : weight / near.size();
  for (size_t k = 0; k < near.size(); ++k) {
    const double s = PairOrderWeight(e_near[k], e_far[k]);
    batch.poses.push_back(near[k]);
    batch.weights.push_back(per_pair * s);
    batch.poses.push_back(far[k]);
    batch.weights.push_back(-per_pair * s);
  }
  return batch;
}

TrainingLogRow MaximumLikelihoodTrainer::Step(int step, int example, Rng& rng) {
  const TrainingExample& training = examples_.at(example);
  const ChainStart start = initializer_(example, rng);
  auto fixed = [&training](const Pose& pose) {
    return training.fixed_energy ? training.fixed_energy({pose})[0] : 0.0;
  };
  const MetropolisChain chain = sampler_.Run(
      [&](const Pose& pose) {
        return network_.Forward(training.make_input({pose}))[0] + fixed(pose);
      },
      start.pose, rng);
  std::vector<Pose> positives = {training.ground_truth};
  const MetropolisProposal spread(config_.truth_spread.sigmas);
  for (int p = 1; p < config_.truth_spread.count; ++p) {
    positives.push_back(spread.Propose(training.ground_truth, rng));
  }
  LikelihoodGradientBatch batch =
      MakeLikelihoodGradientBatch(positives, chain.samples);
  TrainingLogRow row;
  row.step = step;
  const size_t num_wrong =
      std::min(start.wrong_candidates.size(),
               static_cast<size_t>(config_.search_negatives));
  if (num_wrong > 0) {
    const size_t num_right =
        std::min(start.right_candidates.size(),
                 static_cast<size_t>(config_.search_positives));
    std::vector<Pose> right = {training.ground_truth};
    right.insert(right.end(), start.right_candidates.begin(),
                 start.right_candidates.begin() + num_right);
    const std::vector<Pose> wrong(start.wrong_candidates.begin(),
                                  start.wrong_candidates.begin() + num_wrong);
    std::vector<Pose> scored = right;
    scored.insert(scored.end(), wrong.begin(), wrong.end());
    std::vector<double> energies =
        network_.Forward(training.make_input(scored));
    if (training.fixed_energy) {
      const std::vector<double> fixed_part = training.fixed_energy(scored);
      for (size_t k = 0; k < energies.size(); ++k) energies[k] += fixed_part[k];
    }
    const LikelihoodGradientBatch search = MakeSearchLikelihoodBatch(
        right, wrong, energies, &row.search_truth_share);
    // poses[0] of both batches is H_gt: its weights add.
    batch.weights[0] += search.weights[0];
    batch.poses.insert(batch.poses.end(), search.poses.begin() + 1,
                       search.poses.end());
    batch.weights.insert(batch.weights.end(), search.weights.begin() + 1,
                         search.weights.end());
  }
  if (config_.near_ranking.pairs > 0) {
    std::vector<Pose> near, far, both;
    for (int k = 0; k < config_.near_ranking.pairs; ++k) {
      far.push_back(DrawFarPose(config_.near_ranking, training.ground_truth,
                                training.pixel_tangent_steps, rng));
      near.push_back(
          InterpolatePose(training.ground_truth, far.back(), rng.Uniform()));
      both.push_back(near.back());
      both.push_back(far.back());
    }
    std::vector<double> energies = network_.Forward(training.make_input(both));
    if (training.fixed_energy) {
      const std::vector<double> fixed_part = training.fixed_energy(both);
      for (size_t k = 0; k < energies.size(); ++k) energies[k] += fixed_part[k];
    }
    std::vector<double> e_near, e_far;
    for (size_t k = 0; k < energies.size(); k += 2) {
      e_near.push_back(energies[k]);
      e_far.push_back(energies[k + 1]);
    }
    const LikelihoodGradientBatch ranking = MakeNearRankingBatch(
        near, far, e_near, e_far, config_.near_ranking.weight);
    batch.poses.insert(batch.poses.end(), ranking.poses.begin(),
                       ranking.poses.end());
    batch.weights.insert(batch.weights.end(), ranking.weights.begin(),
                         ranking.weights.end());
  }
  const CnnInput input = training.make_input(batch.poses);
  network_.ZeroGradient();
  const std::vector<double> energies =
      network_.AccumulateGradient(input, batch.weights, &row.saturated_share);
  // poses[0] of the batch is H_gt: its image is the truth on its own depth.
  if (config_.depth_ranking.pairs > 0) AddDepthRanking(training, input, rng);
  row.gradient_norm = network_.GradientNorms();
  row.learning_rate = config_.schedule.Rate(step);
  row.step_norm = config_.step_rule == StepRule::kSgd
                      ? network_.SgdStep(row.learning_rate)
                      : network_.LayerNormalizedStep(row.learning_rate);
  row.energy_ground_truth = energies[0] + fixed(batch.poses[0]);
  row.mean_sample_energy =
      std::accumulate(chain.energies.begin(), chain.energies.end(), 0.0) /
      chain.energies.size();
  row.min_sample_energy =
      *std::min_element(chain.energies.begin(), chain.energies.end());
  row.acceptance_rate = chain.kept_acceptance_rate();
  LogChainDistances(training.ground_truth, start.pose, chain.samples, row);
  return row;
}

void MaximumLikelihoodTrainer::AddDepthRanking(const TrainingExample& training,
                                               const CnnInput& own, Rng& rng) {
  const DepthShiftRanking& ranking = config_.depth_ranking;
  const std::vector<Pose> truth = {training.ground_truth};
  // Image 0: the truth on its own depth (own's image 0); image 1 + j: the
  // j-th shift of the depth, or of the pose.
  CnnInput input(1 + ranking.pairs, own.channels, own.size_px);
  std::copy(own.Image(0), own.Image(0) + own.ImageSize(), input.Image(0));
  std::vector<double> shifts_mm;
  for (int j = 0; j < ranking.pairs; ++j) {
    const double sign = rng.Uniform() < 0.5 ? -1.0 : 1.0;
    const double shift_px = sign * ranking.max_shift_px * (1.0 - rng.Uniform());
    shifts_mm.push_back(shift_px * training.pixel_tangent_steps[5]);
  }
  if (ranking.move_pose) {
    std::vector<Pose> moved;
    for (const double shift_mm : shifts_mm) {
      moved.emplace_back(training.ground_truth.rotation(),
                         training.ground_truth.translation_mm() +
                             Eigen::Vector3d(0.0, 0.0, shift_mm));
    }
    const CnnInput shifted = training.make_input(moved);
    std::copy(shifted.values.begin(), shifted.values.end(), input.Image(1));
  } else {
    for (int j = 0; j < ranking.pairs; ++j) {
      const CnnInput shifted = training.make_shifted_input(truth, shifts_mm[j]);
      std::copy(shifted.values.begin(), shifted.values.end(),
                input.Image(1 + j));
    }
  }
  const std::vector<double> f = network_.Forward(input);
  std::vector<double> weights(input.batch, 0.0);
  const double per_pair = ranking.weight / ranking.pairs;
  for (int j = 0; j < ranking.pairs; ++j) {
    const double s = PairOrderWeight(f[0], f[1 + j]);
    weights[0] += per_pair * s;
    weights[1 + j] = -per_pair * s;
  }
  network_.AccumulateGradient(input, weights);
}

TrainingState MaximumLikelihoodTrainer::Run(
    uint64_t seed, int max_steps,
    const std::function<void(const TrainingLogRow&)>& on_step,
    const std::function<void(int steps_done)>& on_start) {
  Rng rng(seed);
  TrainingState state;
  if (!config_.checkpoint_path.empty() && FileExists(config_.checkpoint_path)) {
    state = ReadCheckpoint(config_.checkpoint_path);
    if (state.header.architecture != network_.architecture()) {
      throw Error(config_.checkpoint_path + ": checkpoint of architecture " +
                  state.header.architecture.ToString() + ", the network is " +
                  network_.architecture().ToString());
    }
    network_.SetParameters(state.parameters);
    std::istringstream engine(state.rng_state);
    engine >> rng.engine();
    if (!engine) {
      throw Error(config_.checkpoint_path + ": unreadable rng state");
    }
    // The average of steps the checkpoint did not average cannot be rebuilt,
    // and one it holds must not be yielded by a run that averages nothing.
    const int expected_average =
        config_.average_from_step >= 0
            ? std::max(0, state.step - config_.average_from_step)
            : 0;
    if (state.num_averaged != expected_average) {
      throw Error(config_.checkpoint_path + ": checkpoint at step " +
                  std::to_string(state.step) + " holds the mean of " +
                  std::to_string(state.num_averaged) +
                  " steps' weights, average_from_step " +
                  std::to_string(config_.average_from_step) + " asks for " +
                  std::to_string(expected_average) +
                  ": resume with the average start the run began with (or, "
                  "to average from now on, with its step)");
    }
  } else {
    state.header = network_.header();
    state.header.architecture = network_.architecture();
    state.parameters = network_.Parameters();
    state.best_parameters = state.parameters;
  }
  if (on_start) on_start(state.step);
  const bool averaging = config_.average_from_step >= 0;
  int taken = 0;
  while (state.step < config_.num_steps &&
         (max_steps < 0 || taken < max_steps)) {
    const auto start = std::chrono::steady_clock::now();
    const int example =
        rng.UniformInt(0, static_cast<int>(examples_.size()) - 1);
    TrainingLogRow row = Step(state.step, example, rng);
    ++state.step;
    state.parameters = network_.Parameters();
    if (averaging && state.step > config_.average_from_step) {
      AddToAverage(state.parameters, state.averaged_parameters,
                   state.num_averaged);
    }
    if (state.step % config_.validation_interval == 0) {
      const bool validate_average = state.num_averaged > 0;
      if (validate_average) network_.SetParameters(state.averaged_parameters);
      const Validation validation = validator_();
      if (validate_average) network_.SetParameters(state.parameters);
      row.validation_accuracy = validation.accuracy_percent;
      row.validation_instances = validation.instances;
      if ((!averaging || validate_average) &&
          row.validation_accuracy > state.best_accuracy) {
        state.best_accuracy = row.validation_accuracy;
        state.best_step = state.step;
        state.best_parameters =
            validate_average ? state.averaged_parameters : state.parameters;
      }
    }
    row.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    state.log.push_back(row);
    state.rng_state = EngineState(rng);
    if (!config_.checkpoint_path.empty()) {
      WriteCheckpoint(config_.checkpoint_path, state);
    }
    if (on_step) on_step(row);
    ++taken;
  }
  return state;
}

}  // namespace posesynth

#pragma once

#include <string>
#include <vector>

#include "posesynth/cnn/weights_file.h"

namespace posesynth {

// One row of the training log: one SGD step of the maximum-likelihood
// training (Krull et al. 2015, Sec. 3.4 and 4.2).
// The per-layer columns are the diagnostics of docs/cnn_energy.md: a
// saturated network has an energy flat in H and a vanishing gradient.
struct TrainingLogRow {
  int step = 0;                       // 0-based index of the step
  double energy_ground_truth = 0.0;   // E(H_gt) before the step
  double mean_sample_energy = 0.0;    // (1/N) sum_k E(H_k), same weights
  double min_sample_energy = 0.0;     // min_k E(H_k), same weights
  double acceptance_rate = 0.0;       // of the chain's steps after burn-in
  double learning_rate = 0.0;         // the step's scale * gamma_t
  double validation_accuracy = -1.0;  // percent correct; -1: not validated
  int validation_instances = 0;       // frames the accuracy is over
  double seconds = 0.0;               // wall time of the step + validation
  // w_gt, the truth's share of the likelihood among the search's wrong
  // candidates, or with search positives theirs and the truth's
  // (MakeSearchLikelihoodBatch); -1: no such candidates.
  double search_truth_share = -1.0;
  // Where the step's chain ran, against H_gt (the angle of R R_gt^-1 in
  // degrees, |t - t_gt| in mm): its start (the inference result with the
  // weights before the step) and the median over its kept samples. -1: not
  // logged (checkpoints before version 4).
  double chain_start_rotation_deg = -1.0;
  double chain_start_translation_mm = -1.0;
  double chain_rotation_deg = -1.0;
  double chain_translation_mm = -1.0;
  // Share of tanh outputs with |tanh| > 0.99 over the step's gradient batch
  // (H_gt and the samples), per hidden layer C1..C4, F1, F2.
  std::vector<double> saturated_share;
  // |dL/dtheta_l| and |step_l| per layer C1..F3, before and in the step.
  std::vector<double> gradient_norm;
  std::vector<double> step_norm;
};

// Everything a stopped training run needs to continue exactly where it was.
struct TrainingState {
  int step = 0;  // steps done
  WeightsHeader header;
  std::vector<float> parameters;       // current weights
  std::vector<float> best_parameters;  // highest validation accuracy so far
  double best_accuracy = -1.0;         // percent; -1: never validated
  int best_step = -1;                  // steps done when it was reached
  // With TrainerConfig::average_from_step: the mean of the weights after
  // each of the last num_averaged steps (empty and 0 without averaging).
  std::vector<float> averaged_parameters;
  int num_averaged = 0;
  std::string rng_state;  // the training Rng's engine, as text
  std::vector<TrainingLogRow> log;
};

// The weights a run yields: the average of the iterates when there is one
// (TrainerConfig::average_from_step), else the best validated weights, else
// the current ones.
const std::vector<float>& ResultParameters(const TrainingState& state);

// Binary: "PSTRAINC", uint32 version (5), int32 step, double best_accuracy,
// int32 best_step, uint32 n + rng_state, uint32 rows + rows (int32 step,
// seven doubles: E(H_gt), mean and min sample E, acceptance, rate,
// validation accuracy, seconds; int32 validation instances; double
// search_truth_share; four doubles of the chain's distances; uint32 n + n
// doubles for each of saturated_share, gradient_norm, step_norm), the
// current and the best weights as WriteWeights blocks, int32 num_averaged
// and, when it is positive, the averaged weights as a third block, "PSEND".
// Versions 1-4 still read: 4 without the average (read as none), 3 without
// the chain's distances (read as -1), 2 also without search_truth_share
// (read as -1), 1 with rows of int32 step + six doubles only.
// Written to path + ".partial" and renamed onto path (atomic on POSIX), so a
// run killed while writing leaves the previous checkpoint intact.
void WriteCheckpoint(const std::string& path, const TrainingState& state);
// Throws posesynth::Error naming the file for a missing, foreign, truncated
// or inconsistent checkpoint.
TrainingState ReadCheckpoint(const std::string& path);

}  // namespace posesynth

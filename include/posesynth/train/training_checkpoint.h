#pragma once

#include <string>
#include <vector>

#include "posesynth/cnn/weights_file.h"

namespace posesynth {

// One row of the training log: one SGD step of the maximum-likelihood
// training (Krull et al. 2015, Sec. 3.4 and 4.2).
struct TrainingLogRow {
  int step = 0;                       // 0-based index of the step
  double energy_ground_truth = 0.0;   // E(H_gt) before the step
  double mean_sample_energy = 0.0;    // (1/N) sum_k E(H_k), same weights
  double acceptance_rate = 0.0;       // of the chain's steps after burn-in
  double learning_rate = 0.0;         // the step's scale * gamma_t
  double validation_accuracy = -1.0;  // percent correct; -1: not validated
  double seconds = 0.0;               // wall time of the step + validation
};

// Everything a stopped training run needs to continue exactly where it was.
struct TrainingState {
  int step = 0;  // steps done
  WeightsHeader header;
  std::vector<float> parameters;       // current weights
  std::vector<float> best_parameters;  // highest validation accuracy so far
  double best_accuracy = -1.0;         // percent; -1: never validated
  int best_step = -1;                  // steps done when it was reached
  std::string rng_state;               // the training Rng's engine, as text
  std::vector<TrainingLogRow> log;
};

// Binary: "PSTRAINC", uint32 version (1), int32 step, double best_accuracy,
// int32 best_step, uint32 n + rng_state, uint32 rows + rows (int32 step,
// six doubles), the current and the best weights as WriteWeights blocks,
// "PSEND". Written to path + ".tmp" and renamed onto path (atomic on POSIX),
// so a run killed while writing leaves the previous checkpoint intact.
void WriteCheckpoint(const std::string& path, const TrainingState& state);
// Throws posesynth::Error naming the file for a missing, foreign, truncated
// or inconsistent checkpoint.
TrainingState ReadCheckpoint(const std::string& path);

}  // namespace posesynth

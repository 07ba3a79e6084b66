#pragma once

#include <string>
#include <vector>

#include "posesynth/train/training_checkpoint.h"

namespace posesynth {

// The training log as CSV, one row per SGD step:
//   step,energy_ground_truth,mean_sample_energy,min_sample_energy,
//   acceptance_rate,learning_rate,validation_accuracy_percent,
//   validation_instances,saturated_C1..saturated_F2,
//   gradient_norm_C1..gradient_norm_F3,step_norm_C1..step_norm_F3,
//   search_truth_share,seconds
// (the validation columns empty where the step was not validated,
// search_truth_share where the step had no search negatives).
// Throws posesynth::Error when the file cannot be written.
void WriteTrainingLogCsv(const std::string& path,
                         const std::vector<TrainingLogRow>& log);

// A PNG of the log (OpenCV drawing), four panels per step: E(H_gt) with
// the mean and minimum sample energy; the validation accuracy in percent;
// the share of saturated units per hidden layer; log10 of the gradient
// norm per layer.
void WriteTrainingLogPlot(const std::string& path,
                          const std::vector<TrainingLogRow>& log);

}  // namespace posesynth

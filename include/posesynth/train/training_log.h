#pragma once

#include <string>
#include <vector>

#include "posesynth/train/training_checkpoint.h"

namespace posesynth {

// The training log as CSV, one row per SGD step:
//   step,energy_ground_truth,mean_sample_energy,acceptance_rate,
//   learning_rate,validation_accuracy_percent,seconds
// (validation_accuracy_percent empty where the step was not validated).
// Throws posesynth::Error when the file cannot be written.
void WriteTrainingLogCsv(const std::string& path,
                         const std::vector<TrainingLogRow>& log);

// A PNG of the log (OpenCV drawing): top panel E(H_gt) and the mean sample
// energy per step, bottom panel the validation accuracy in percent.
void WriteTrainingLogPlot(const std::string& path,
                          const std::vector<TrainingLogRow>& log);

}  // namespace posesynth

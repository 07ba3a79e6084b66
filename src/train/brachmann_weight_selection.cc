#include "posesynth/train/brachmann_weight_selection.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "posesynth/cnn/energy_network.h"
#include "posesynth/cnn/weights_file.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/estimate/dataset_estimation.h"

namespace posesynth {
namespace {

// Percent correct, -1 where there is no instance (below any real score).
double Accuracy(const BrachmannWeightScore& score) {
  const AccuracyCount& all = score.summary.all_instances;
  return all.num_instances > 0 ? all.PercentCorrect() : -1.0;
}

}  // namespace

std::vector<BrachmannWeightScore> ScoreBrachmannWeights(
    const std::vector<double>& brachmann_weights,
    const BrachmannWeightValidation& validation) {
  for (double weight : brachmann_weights) ValidateBrachmannWeight(weight);
  const std::string& weights_path = validation.energies.cnn.weights_path;
  if (weights_path.empty()) {
    throw Error("ScoreBrachmannWeights: no weights file of f");
  }
  // Fail on a bad weights file or search energy before the long loop.
  EnergyNetwork::Load(weights_path);
  if (!validation.search_energy.empty()) {
    MakeEnergy(validation.search_energy, validation.energies);
  }

  std::vector<BrachmannWeightScore> scores;
  for (double weight : brachmann_weights) {
    DatasetRunInputs inputs = validation.inputs;
    if (!inputs.progress_label.empty()) {
      char label[64];
      std::snprintf(label, sizeof(label), " alpha %g", weight);
      inputs.progress_label += label;
    }
    // Each thread its own network (with this alpha), energy and search.
    const DatasetEstimates estimates =
        EstimateDataset(inputs, validation.frames, validation.seed, [&]() {
          auto network = std::make_shared<EnergyNetwork>(
              EnergyNetwork::Load(weights_path));
          network->SetBrachmannWeight(weight);
          EstimatorThread thread;
          thread.energies.push_back(
              std::make_unique<CnnEnergy>(network, validation.energies.cnn));
          Energy* search = nullptr;
          if (!validation.search_energy.empty()) {
            thread.energies.push_back(
                MakeEnergy(validation.search_energy, validation.energies));
            search = thread.energies.back().get();
          }
          thread.estimator = std::make_unique<PoseEstimator>(
              validation.estimator, *thread.energies.front(), search);
          return thread;
        });
    BrachmannWeightScore score;
    score.brachmann_weight = weight;
    score.summary = Summarize(EvaluatePoseEstimates(
        *inputs.dataset, estimates.Results(), validation.evaluation));
    scores.push_back(score);
  }
  return scores;
}

size_t BestBrachmannWeight(const std::vector<BrachmannWeightScore>& scores) {
  if (scores.empty()) throw Error("BestBrachmannWeight: no candidate weight");
  size_t best = 0;
  for (size_t k = 1; k < scores.size(); ++k) {
    if (Accuracy(scores[k]) > Accuracy(scores[best])) best = k;
  }
  return best;
}

std::string BrachmannWeightTable(
    const std::vector<BrachmannWeightScore>& scores) {
  const size_t best = scores.empty() ? 0 : BestBrachmannWeight(scores);
  std::string table =
      "alpha (E = alpha E_B + f)  correct  instances  % correct\n"
      "-------------------------  -------  ---------  ---------\n";
  char line[128];
  for (size_t k = 0; k < scores.size(); ++k) {
    const AccuracyCount& all = scores[k].summary.all_instances;
    std::snprintf(line, sizeof(line), "%25g  %7d  %9d  %9.2f%s\n",
                  scores[k].brachmann_weight, all.num_correct,
                  all.num_instances, all.PercentCorrect(),
                  k == best ? "  <- best" : "");
    table += line;
  }
  return table;
}

std::string BrachmannWeightCsv(
    const std::vector<BrachmannWeightScore>& scores) {
  std::string csv = "brachmann_weight,correct,instances,accuracy_percent\n";
  char line[128];
  for (const BrachmannWeightScore& score : scores) {
    const AccuracyCount& all = score.summary.all_instances;
    std::snprintf(line, sizeof(line), "%.17g,%d,%d,%.17g\n",
                  score.brachmann_weight, all.num_correct, all.num_instances,
                  all.PercentCorrect());
    csv += line;
  }
  return csv;
}

}  // namespace posesynth

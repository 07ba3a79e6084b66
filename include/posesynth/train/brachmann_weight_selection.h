#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "posesynth/energy/energy_factory.h"
#include "posesynth/estimate/dataset_runner.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/eval/evaluation.h"
#include "posesynth/eval/evaluation_summary.h"

namespace posesynth {

// The weight alpha of posesynth's residual energy (docs/cnn_energy.md),
//   E(H) = alpha E_B(H) + f(x, r(H); theta),
// chosen after f is trained: the energy is the product of two experts,
// exp(-E) = exp(-alpha E_B) exp(-f), and alpha, the one number that says how
// much Brachmann's hand-made expert counts beside the learned one, is chosen
// as the trainer chooses theta, by the accuracy of the whole inference on
// validation frames. alpha = 0 is the paper's energy (f alone); a large
// alpha leaves Brachmann's ranking, f only breaking its ties. Not in the
// paper.

// One candidate weight and the validation accuracy of its inference.
struct BrachmannWeightScore {
  double brachmann_weight = 0.0;
  EvaluationSummary summary;  // of the validation frames
};

// What the inference is validated on, and how it runs.
struct BrachmannWeightValidation {
  DatasetRunInputs inputs;  // the validation split, forest and models
  std::vector<FrameToRun> frames;
  uint64_t seed = 1;  // of the hypotheses: the same for every weight
  PoseEstimatorConfig estimator;
  // energies.cnn.weights_path holds f (any brachmann_weight it records is
  // replaced by each candidate); energies.brachmann is E_B.
  EnergyFactoryConfig energies;
  // The energy of the search (MakeEnergy's names); empty: the residual
  // energy searches too.
  std::string search_energy;
  EvaluationOptions evaluation;  // split and objects of the frames
};

// Runs the inference on the validation frames once per weight (each frame's
// hypotheses drawn as EstimateDataset draws them, the same for every
// weight) and scores it. Throws posesynth::Error on a negative or
// non-finite weight, before any estimate.
std::vector<BrachmannWeightScore> ScoreBrachmannWeights(
    const std::vector<double>& brachmann_weights,
    const BrachmannWeightValidation& validation);

// The index of the highest percent correct over all instances, the first of
// equal ones (so that the order of the candidates says which to prefer); a
// score without instances is never chosen over one with. Throws
// posesynth::Error on an empty list.
size_t BestBrachmannWeight(const std::vector<BrachmannWeightScore>& scores);

// A readable table (weight, correct, instances, percent, the best marked)
// and its CSV (brachmann_weight,correct,instances,accuracy_percent).
std::string BrachmannWeightTable(
    const std::vector<BrachmannWeightScore>& scores);
std::string BrachmannWeightCsv(const std::vector<BrachmannWeightScore>& scores);

}  // namespace posesynth

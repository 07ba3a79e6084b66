#include "posesynth/estimate/scheme_ablation.h"

#include "posesynth/core/rng.h"

namespace posesynth {

uint64_t AblationInstanceKey(int scene_id, int im_id, int gt_index) {
  return (static_cast<uint64_t>(scene_id) << 40) |
         (static_cast<uint64_t>(im_id) << 8) | static_cast<uint64_t>(gt_index);
}

std::vector<AblationRecord> AblateSchemes(
    PoseEstimator& estimator,
    const std::vector<std::unique_ptr<RefinementScheme>>& schemes,
    const Observation& observation, int obj_id, const Pose& truth,
    const PoseErrors& errors, uint64_t seed, uint64_t key) {
  Energy& energy = estimator.energy();
  Rng hypothesis_rng = Rng(seed).Fork(2 * key);
  EstimateStats hypothesis_stats;
  const std::vector<ScoredPose> hypotheses = estimator.ScoredHypotheses(
      observation, hypothesis_rng, &hypothesis_stats);
  const double truth_energy = energy.Evaluate(observation, truth);
  std::vector<AblationRecord> records;
  for (const std::unique_ptr<RefinementScheme>& scheme : schemes) {
    AblationRecord record;
    record.scheme = scheme->name();
    record.obj_id = obj_id;
    record.truth_energy = truth_energy;
    EstimateStats stats = hypothesis_stats;
    Pose estimate;
    if (hypotheses.empty()) {
      record.estimate_energy = energy.Evaluate(observation, estimate);
    } else {
      Rng scheme_rng = Rng(seed).Fork(2 * key + 1);
      const ScoredPose refined = estimator.Refine(observation, hypotheses,
                                                  *scheme, scheme_rng, &stats);
      estimate = refined.pose;
      record.estimate_energy = refined.energy;
    }
    record.correct = !hypotheses.empty() && errors.IsCorrect(estimate, truth);
    record.rotation_error_deg = PoseErrors::RotationErrorDeg(estimate, truth);
    record.translation_error_mm =
        PoseErrors::TranslationErrorMm(estimate, truth);
    record.seconds = stats.total_s();
    record.energy_evaluations = stats.energy_evaluations;
    records.push_back(record);
  }
  return records;
}

}  // namespace posesynth

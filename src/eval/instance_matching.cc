#include "posesynth/eval/instance_matching.h"

#include <algorithm>
#include <numeric>

namespace posesynth {

std::vector<InstanceEvaluation> MatchEstimatesToInstances(
    const PoseErrors& errors, const Camera& camera,
    const std::vector<Pose>& truths, const std::vector<PoseEstimate>& estimates,
    double correct_fraction_of_diameter, int* num_unmatched_estimates) {
  const size_t num_truths = truths.size();
  // The top n estimates by decreasing score, ties in input order.
  std::vector<size_t> order(estimates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return estimates[a].score > estimates[b].score;
  });
  if (order.size() > num_truths) order.resize(num_truths);

  // criterion[i][g]: ADD or ADD-S of the i-th considered estimate to truth g.
  std::vector<std::vector<double>> criterion(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    for (const Pose& truth : truths) {
      criterion[i].push_back(
          errors.CriterionErrorMm(estimates[order[i]].pose, truth));
    }
  }

  const double threshold_mm =
      correct_fraction_of_diameter * errors.diameter_mm();
  std::vector<int> estimate_of_truth(num_truths, -1);
  std::vector<bool> estimate_matched(order.size(), false);
  // Pass 1 (BOP): matches below the threshold; pass 2: the rest, for the
  // errors only.
  for (const bool below_threshold_only : {true, false}) {
    for (size_t i = 0; i < order.size(); ++i) {
      if (estimate_matched[i]) continue;
      int best_truth = -1;
      double best_error = below_threshold_only
                              ? threshold_mm
                              : std::numeric_limits<double>::infinity();
      for (size_t g = 0; g < num_truths; ++g) {
        if (estimate_of_truth[g] < 0 && criterion[i][g] < best_error) {
          best_truth = static_cast<int>(g);
          best_error = criterion[i][g];
        }
      }
      if (best_truth >= 0) {
        estimate_of_truth[best_truth] = static_cast<int>(i);
        estimate_matched[i] = true;
      }
    }
  }

  std::vector<InstanceEvaluation> result(num_truths);
  for (size_t g = 0; g < num_truths; ++g) {
    const int i = estimate_of_truth[g];
    if (i < 0) continue;
    InstanceEvaluation& instance = result[g];
    const PoseEstimate& estimate = estimates[order[i]];
    const Pose& truth = truths[g];
    instance.has_estimate = true;
    instance.score = estimate.score;
    instance.add_mm = errors.AddMm(estimate.pose, truth);
    instance.adds_mm = errors.AddsMm(estimate.pose, truth);
    instance.mssd_mm = errors.MssdMm(estimate.pose, truth);
    instance.mspd_px = errors.MspdPx(estimate.pose, truth, camera);
    instance.rotation_error_deg =
        PoseErrors::RotationErrorDeg(estimate.pose, truth);
    instance.translation_error_mm =
        PoseErrors::TranslationErrorMm(estimate.pose, truth);
    instance.correct = criterion[i][g] < threshold_mm;
  }
  if (num_unmatched_estimates != nullptr) {
    *num_unmatched_estimates = static_cast<int>(
        estimates.size() -
        std::count(estimate_matched.begin(), estimate_matched.end(), true));
  }
  return result;
}

}  // namespace posesynth

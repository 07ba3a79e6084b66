#include "posesynth/eval/bop19_score.h"

#include <functional>
#include <numeric>

namespace posesynth {
namespace {

// The valid instances of `target` matched at threshold `threshold`, when
// error(e, g) is the error of estimate e at instance g.
int CountMatches(const TargetErrors& target, double threshold,
                 const std::function<double(const PairErrors&)>& error) {
  std::vector<bool> matched(target.gt_index.size(), false);
  int count = 0;
  for (size_t e = 0; e < target.errors.size(); ++e) {
    int best = -1;
    double best_error = threshold;
    for (size_t g = 0; g < target.gt_index.size(); ++g) {
      if (!target.gt_valid[g] || matched[g]) continue;
      const double value = error(target.errors[e][g]);
      if (value < best_error) {
        best = static_cast<int>(g);
        best_error = value;
      }
    }
    if (best >= 0) {
      matched[best] = true;
      ++count;
    }
  }
  return count;
}

RecallCurve Curve(
    const std::vector<const TargetErrors*>& targets, int num_targets,
    const std::vector<double>& thresholds,
    const std::function<double(const TargetErrors&, double)>& scale,
    const std::function<double(const PairErrors&)>& error) {
  RecallCurve curve;
  curve.thresholds = thresholds;
  for (double threshold : thresholds) {
    int matches = 0;
    for (const TargetErrors* target : targets) {
      matches += CountMatches(*target, scale(*target, threshold), error);
    }
    curve.recalls.push_back(
        num_targets > 0 ? static_cast<double>(matches) / num_targets : 0.0);
  }
  if (!curve.recalls.empty()) {
    curve.average_recall =
        std::accumulate(curve.recalls.begin(), curve.recalls.end(), 0.0) /
        curve.recalls.size();
  }
  return curve;
}

Bop19Recalls Recalls(const std::vector<const TargetErrors*>& targets,
                     const Bop19Thresholds& thresholds) {
  Bop19Recalls recalls;
  for (const TargetErrors* target : targets) {
    for (bool valid : target->gt_valid) recalls.num_targets += valid;
  }
  // VSD: every tolerance with every threshold.
  const size_t num_taus = thresholds.vsd_taus.size();
  const auto unscaled = [](const TargetErrors&, double th) { return th; };
  for (size_t tau = 0; tau < num_taus; ++tau) {
    const RecallCurve at_tau =
        Curve(targets, recalls.num_targets, thresholds.vsd_correct, unscaled,
              [tau](const PairErrors& pair) { return pair.vsd[tau]; });
    recalls.vsd.thresholds.insert(recalls.vsd.thresholds.end(),
                                  at_tau.thresholds.begin(),
                                  at_tau.thresholds.end());
    recalls.vsd.recalls.insert(recalls.vsd.recalls.end(),
                               at_tau.recalls.begin(), at_tau.recalls.end());
  }
  recalls.vsd_over_taus.thresholds = thresholds.vsd_correct;
  for (size_t t = 0; t < thresholds.vsd_correct.size(); ++t) {
    double sum = 0.0;
    for (size_t tau = 0; tau < num_taus; ++tau) {
      sum += recalls.vsd.recalls[tau * thresholds.vsd_correct.size() + t];
    }
    recalls.vsd_over_taus.recalls.push_back(num_taus > 0 ? sum / num_taus
                                                         : 0.0);
  }
  if (!recalls.vsd.recalls.empty()) {
    recalls.vsd.average_recall =
        std::accumulate(recalls.vsd.recalls.begin(), recalls.vsd.recalls.end(),
                        0.0) /
        recalls.vsd.recalls.size();
  }
  recalls.vsd_over_taus.average_recall = recalls.vsd.average_recall;
  recalls.mssd = Curve(
      targets, recalls.num_targets, thresholds.mssd_correct,
      [](const TargetErrors& t, double th) { return th * t.diameter_mm; },
      [](const PairErrors& pair) { return pair.mssd_mm; });
  recalls.mspd = Curve(
      targets, recalls.num_targets, thresholds.mspd_correct_px,
      [](const TargetErrors& t, double th) {
        return th * t.image_width / 640.0;
      },
      [](const PairErrors& pair) { return pair.mspd_px; });
  recalls.ar = (recalls.vsd.average_recall + recalls.mssd.average_recall +
                recalls.mspd.average_recall) /
               3.0;
  return recalls;
}

}  // namespace

Bop19Score ScoreBop19(const std::vector<TargetErrors>& targets,
                      const Bop19Thresholds& thresholds) {
  std::vector<const TargetErrors*> all;
  std::map<int, std::vector<const TargetErrors*>> by_object;
  for (const TargetErrors& target : targets) {
    all.push_back(&target);
    by_object[target.obj_id].push_back(&target);
  }
  Bop19Score score;
  score.all = Recalls(all, thresholds);
  for (const auto& [obj_id, object_targets] : by_object) {
    score.objects[obj_id] = Recalls(object_targets, thresholds);
  }
  return score;
}

}  // namespace posesynth

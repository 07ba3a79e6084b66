#include "posesynth/estimate/preemptive_ranking.h"

#include <algorithm>
#include <numeric>

#include "posesynth/core/error.h"

namespace posesynth {

std::vector<Pose> KeepMostConsistent(const std::vector<Pose>& poses,
                                     const CorrespondenceSampler& sampler,
                                     const PreemptiveRankingConfig& config,
                                     Rng& rng) {
  if (config.keep < 0 || config.num_samples < 1 || !(config.inlier_mm > 0)) {
    throw Error(
        "KeepMostConsistent: the config needs keep >= 0, num_samples >= 1 "
        "and inlier_mm > 0");
  }
  if (config.keep == 0 || config.keep >= static_cast<int>(poses.size())) {
    return poses;
  }
  std::vector<Eigen::Vector3d> object_mm, camera_mm;
  Eigen::Vector3d y, x;
  for (int j = 0; j < config.num_samples; ++j) {
    if (sampler.SampleOne(rng, &y, &x)) {
      object_mm.push_back(y);
      camera_mm.push_back(x);
    }
  }
  const double inlier_sq = config.inlier_mm * config.inlier_mm;
  std::vector<int> consensus(poses.size(), 0);
  for (size_t h = 0; h < poses.size(); ++h) {
    const Eigen::Matrix3d& rotation = poses[h].rotation();
    const Eigen::Vector3d& translation = poses[h].translation_mm();
    for (size_t j = 0; j < object_mm.size(); ++j) {
      const Eigen::Vector3d residual =
          rotation * object_mm[j] + translation - camera_mm[j];
      consensus[h] += residual.squaredNorm() < inlier_sq;
    }
  }
  std::vector<size_t> order(poses.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return consensus[a] > consensus[b];
  });
  std::vector<Pose> kept;
  kept.reserve(config.keep);
  for (int k = 0; k < config.keep; ++k) kept.push_back(poses[order[k]]);
  return kept;
}

}  // namespace posesynth

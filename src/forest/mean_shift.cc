#include "posesynth/forest/mean_shift.h"

#include <algorithm>
#include <cmath>

#include "posesynth/core/error.h"

namespace posesynth {

CoordinateMode FindLargestMode(const std::vector<Eigen::Vector3f>& points_mm,
                               double bandwidth_mm, int max_starts) {
  if (points_mm.empty()) throw Error("mean-shift: no points");
  const int n = static_cast<int>(points_mm.size());
  const float h = static_cast<float>(bandwidth_mm);
  const float inverse_two_h2 = 1.0f / (2.0f * h * h);
  const float h2 = h * h;
  const int starts = std::min(n, std::max(1, max_starts));

  CoordinateMode best;
  best.support = -1;
  for (int s = 0; s < starts; ++s) {
    Eigen::Vector3f mode = points_mm[static_cast<int64_t>(s) * n / starts];
    for (int step = 0; step < 100; ++step) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      float weight_sum = 0.0f;
      for (const Eigen::Vector3f& point : points_mm) {
        const float w =
            std::exp(-(point - mode).squaredNorm() * inverse_two_h2);
        sum += w * point;
        weight_sum += w;
      }
      if (weight_sum <= 0.0f) break;
      const Eigen::Vector3f next = sum / weight_sum;
      const float shift = (next - mode).norm();
      mode = next;
      if (shift < 0.01f * h) break;
    }
    int support = 0;
    float squared_sum = 0.0f;
    for (const Eigen::Vector3f& point : points_mm) {
      const float d2 = (point - mode).squaredNorm();
      if (d2 <= h2) {
        ++support;
        squared_sum += d2;
      }
    }
    if (support > best.support) {
      best.center_mm = mode;
      best.support = support;
      best.spread_mm = support > 0 ? std::sqrt(squared_sum / support) : 0.0f;
    }
  }
  return best;
}

}  // namespace posesynth

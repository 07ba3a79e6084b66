#include "posesynth/eval/vsd.h"

#include <cmath>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

std::vector<double> VsdErrors(const cv::Mat& depth_est_mm,
                              const cv::Mat& depth_gt_mm,
                              const cv::Mat& depth_test_mm,
                              const Camera& camera, double diameter_mm,
                              double delta_mm,
                              const std::vector<double>& taus) {
  for (const cv::Mat* image : {&depth_est_mm, &depth_gt_mm, &depth_test_mm}) {
    if (image->type() != CV_32FC1 || image->size() != depth_test_mm.size()) {
      throw Error("VsdErrors: the depth images must be CV_32FC1 of one size");
    }
  }
  if (!(diameter_mm > 0.0)) {
    throw Error("VsdErrors: diameter " + std::to_string(diameter_mm) +
                " mm is not positive");
  }
  const double fx = camera.fx(), fy = camera.fy();
  const double cx = camera.cx(), cy = camera.cy();
  const float delta = static_cast<float>(delta_mm);
  int64_t union_count = 0, intersection_count = 0;
  // The normalised distance differences on V_gt & V_est.
  std::vector<double> differences;
  for (int v = 0; v < depth_test_mm.rows; ++v) {
    const float* est = depth_est_mm.ptr<float>(v);
    const float* gt = depth_gt_mm.ptr<float>(v);
    const float* test = depth_test_mm.ptr<float>(v);
    const double y = (v - cy) / fy;
    for (int u = 0; u < depth_test_mm.cols; ++u) {
      if (!(gt[u] > 0.0f) && !(est[u] > 0.0f)) continue;
      const double x = (u - cx) / fx;
      const double scale = std::sqrt(x * x + y * y + 1.0);
      const double d_test = test[u] * scale;
      const double d_gt = gt[u] * scale;
      const double d_est = est[u] * scale;
      const bool no_test = !(test[u] > 0.0f);
      const bool visible_gt =
          gt[u] > 0.0f && (no_test || d_gt - d_test <= delta);
      const bool visible_est =
          est[u] > 0.0f && (no_test || d_est - d_test <= delta || visible_gt);
      if (visible_gt || visible_est) ++union_count;
      if (visible_gt && visible_est) {
        ++intersection_count;
        differences.push_back(std::abs(d_gt - d_est) / diameter_mm);
      }
    }
  }
  std::vector<double> errors;
  for (double tau : taus) {
    if (union_count == 0) {
      errors.push_back(1.0);
      continue;
    }
    int64_t costs = 0;
    for (double difference : differences) costs += difference >= tau;
    errors.push_back(
        static_cast<double>(costs + union_count - intersection_count) /
        static_cast<double>(union_count));
  }
  return errors;
}

}  // namespace posesynth

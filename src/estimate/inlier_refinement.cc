#include "posesynth/estimate/inlier_refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "posesynth/core/error.h"
#include "posesynth/core/kabsch.h"
#include "posesynth/energy/window.h"

namespace posesynth {

InlierRefinement::InlierRefinement(const RefinementConfig& config)
    : config_(config),
      renderer_(config.inlier_window_px, config.inlier_max_triangles) {
  if (config.inlier_num_refined < 1 || !(config.inlier_threshold_mm > 0) ||
      config.inlier_max_steps < 0 || config.inlier_min_inliers < 3) {
    throw Error(
        "InlierRefinement: the config needs inlier_num_refined >= 1, "
        "inlier_threshold_mm > 0, inlier_max_steps >= 0 and "
        "inlier_min_inliers >= 3");
  }
}

void InlierRefinement::FindInliers(
    const Observation& observation, const Pose& pose,
    std::vector<Eigen::Vector3d>* object_points_mm,
    std::vector<Eigen::Vector3d>* camera_points_mm) {
  object_points_mm->clear();
  camera_points_mm->clear();
  const Camera& camera = *observation.camera;
  const RenderWindow window =
      ObjectWindow(camera, pose, observation.model->info.diameter_mm,
                   renderer_.max_window_px());
  if (window.output_width <= 0) return;
  const RenderOutput render =
      renderer_.Render(camera, *observation.model, pose, window);
  const ObjectPrediction& prediction = *observation.prediction;
  const double threshold_sq =
      config_.inlier_threshold_mm * config_.inlier_threshold_mm;
  // A pixel sampled twice (window larger than the object's pixels) counts
  // once.
  cv::Point last(-1, -1);
  for (int row = 0; row < window.output_height; ++row) {
    const uint16_t* label = render.label.ptr<uint16_t>(row);
    for (int col = 0; col < window.output_width; ++col) {
      if (label[col] == 0) continue;
      const cv::Point pixel = WindowSamplePixel(window, col, row);
      if (pixel.x < 0 || pixel.y < 0 || pixel.x >= camera.width() ||
          pixel.y >= camera.height() || pixel == last) {
        continue;
      }
      last = pixel;
      const float depth_mm = observation.depth_mm->at<float>(pixel);
      if (!(depth_mm > 0) || !std::isfinite(depth_mm)) continue;
      const Eigen::Vector3d camera_mm =
          camera.BackProject(Eigen::Vector2d(pixel.x, pixel.y), depth_mm);
      double best_sq = threshold_sq;
      Eigen::Vector3d best_object;
      bool found = false;
      for (const cv::Mat& coordinates : prediction.tree_coordinates_mm) {
        const cv::Vec3f y = coordinates.at<cv::Vec3f>(pixel);
        if (!std::isfinite(y[0])) continue;
        const Eigen::Vector3d object_mm(y[0], y[1], y[2]);
        const double distance_sq = (pose * object_mm - camera_mm).squaredNorm();
        if (distance_sq < best_sq) {
          best_sq = distance_sq;
          best_object = object_mm;
          found = true;
        }
      }
      if (found) {
        object_points_mm->push_back(best_object);
        camera_points_mm->push_back(camera_mm);
      }
    }
  }
}

ScoredPose InlierRefinement::RefineOne(const Observation& observation,
                                       Energy& energy,
                                       const ScoredPose& hypothesis) {
  ScoredPose current = hypothesis;
  std::vector<Eigen::Vector3d> object_points_mm, camera_points_mm;
  for (int step = 0; step < config_.inlier_max_steps; ++step) {
    FindInliers(observation, current.pose, &object_points_mm,
                &camera_points_mm);
    if (static_cast<int>(object_points_mm.size()) <
        config_.inlier_min_inliers) {
      break;
    }
    const std::optional<Pose> pose = Kabsch(object_points_mm, camera_points_mm);
    if (!pose) break;
    const double candidate = energy.Evaluate(observation, *pose);
    if (!(candidate < current.energy)) break;
    current = ScoredPose{*pose, candidate};
  }
  return current;
}

std::vector<ScoredPose> InlierRefinement::Candidates(
    const Observation& observation, Energy& energy,
    const std::vector<ScoredPose>& hypotheses, Rng& /*rng*/) {
  if (hypotheses.empty()) {
    throw Error("InlierRefinement: no hypotheses to refine");
  }
  const int count = std::min<int>(config_.inlier_num_refined,
                                  static_cast<int>(hypotheses.size()));
  std::vector<ScoredPose> refined;
  refined.reserve(count);
  for (int i = 0; i < count; ++i) {
    refined.push_back(RefineOne(observation, energy, hypotheses[i]));
  }
  return refined;
}

ScoredPose InlierRefinement::Refine(const Observation& observation,
                                    Energy& energy,
                                    const std::vector<ScoredPose>& hypotheses,
                                    Rng& rng) {
  const std::vector<ScoredPose> candidates =
      Candidates(observation, energy, hypotheses, rng);
  ScoredPose best = hypotheses.front();
  for (const ScoredPose& refined : candidates) {
    if (refined.energy < best.energy) best = refined;
  }
  return best;
}

ScoredPose NoRefinement::Refine(const Observation& /*observation*/,
                                Energy& /*energy*/,
                                const std::vector<ScoredPose>& hypotheses,
                                Rng& /*rng*/) {
  if (hypotheses.empty()) throw Error("NoRefinement: no hypotheses");
  return *std::min_element(hypotheses.begin(), hypotheses.end(),
                           [](const ScoredPose& a, const ScoredPose& b) {
                             return a.energy < b.energy;
                           });
}

}  // namespace posesynth

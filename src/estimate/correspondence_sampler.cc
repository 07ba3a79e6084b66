#include "posesynth/estimate/correspondence_sampler.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

bool HasDepth(float depth_mm) {
  return std::isfinite(depth_mm) && depth_mm > 0;
}

}  // namespace

CorrespondenceSampler::CorrespondenceSampler(const Observation& observation,
                                             double radius_diameters,
                                             double min_separation_px)
    : observation_(observation),
      radius_diameters_(radius_diameters),
      min_separation_px_(min_separation_px) {
  if (!observation.camera || !observation.depth_mm || !observation.prediction ||
      !observation.model) {
    throw Error(
        "CorrespondenceSampler: the observation lacks camera, depth, "
        "prediction or model");
  }
  const ObjectPrediction& prediction = *observation.prediction;
  const cv::Mat& depth = *observation.depth_mm;
  const cv::Size size(observation.camera->width(),
                      observation.camera->height());
  if (depth.type() != CV_32FC1 || depth.size() != size) {
    throw Error(
        "CorrespondenceSampler: depth image is not CV_32FC1 of the "
        "camera's size");
  }
  if (prediction.probability.type() != CV_32FC1 ||
      prediction.probability.size() != size || prediction.num_trees() == 0) {
    throw Error("CorrespondenceSampler: prediction of object " +
                std::to_string(prediction.obj_id) +
                " has no probability image of the camera's size or no trees");
  }
  for (const cv::Mat& coordinates : prediction.tree_coordinates_mm) {
    if (coordinates.type() != CV_32FC3 || coordinates.size() != size) {
      throw Error("CorrespondenceSampler: prediction of object " +
                  std::to_string(prediction.obj_id) +
                  " has a coordinate image that is not CV_32FC3 of the "
                  "camera's size");
    }
  }
  if (!(observation.model->info.diameter_mm > 0)) {
    throw Error("CorrespondenceSampler: object " +
                std::to_string(observation.model->obj_id) +
                " has no positive diameter");
  }
  double total = 0.0;
  for (int row = 0; row < size.height; ++row) {
    const float* p = prediction.probability.ptr<float>(row);
    const float* d = depth.ptr<float>(row);
    for (int col = 0; col < size.width; ++col) {
      if (!(p[col] > 0.0f) || !HasDepth(d[col])) continue;
      total += p[col];
      pixels_.push_back(row * size.width + col);
      cumulative_probability_.push_back(total);
    }
  }
}

bool CorrespondenceSampler::Correspondence(int col, int row, int tree,
                                           Eigen::Vector3d* object_mm,
                                           Eigen::Vector3d* camera_mm) const {
  const Camera& camera = *observation_.camera;
  if (col < 0 || row < 0 || col >= camera.width() || row >= camera.height()) {
    return false;
  }
  const float depth_mm = observation_.depth_mm->at<float>(row, col);
  if (!HasDepth(depth_mm)) return false;
  const cv::Vec3f y =
      observation_.prediction->tree_coordinates_mm[tree].at<cv::Vec3f>(row,
                                                                       col);
  if (!std::isfinite(y[0]) || !std::isfinite(y[1]) || !std::isfinite(y[2])) {
    return false;
  }
  *object_mm = Eigen::Vector3d(y[0], y[1], y[2]);
  *camera_mm = camera.BackProject(Eigen::Vector2d(col, row), depth_mm);
  return true;
}

void CorrespondenceSampler::DrawPixel(Rng& rng, int* col, int* row) const {
  const double u = rng.Uniform(0.0, cumulative_probability_.back());
  const size_t index = std::min(
      static_cast<size_t>(std::upper_bound(cumulative_probability_.begin(),
                                           cumulative_probability_.end(), u) -
                          cumulative_probability_.begin()),
      pixels_.size() - 1);
  const int width = observation_.camera->width();
  *col = pixels_[index] % width;
  *row = pixels_[index] / width;
}

bool CorrespondenceSampler::SampleOne(Rng& rng, Eigen::Vector3d* object_mm,
                                      Eigen::Vector3d* camera_mm) const {
  if (empty()) return false;
  int col = 0, row = 0;
  DrawPixel(rng, &col, &row);
  return Correspondence(
      col, row, rng.UniformInt(0, observation_.prediction->num_trees() - 1),
      object_mm, camera_mm);
}

bool CorrespondenceSampler::Sample(
    Rng& rng, std::vector<Eigen::Vector3d>* object_points_mm,
    std::vector<Eigen::Vector3d>* camera_points_mm) {
  if (empty()) return false;
  const int num_trees = observation_.prediction->num_trees();
  int col0 = 0, row0 = 0;
  DrawPixel(rng, &col0, &row0);
  Eigen::Vector3d object_mm, camera_mm;
  if (!Correspondence(col0, row0, rng.UniformInt(0, num_trees - 1), &object_mm,
                      &camera_mm)) {
    return false;
  }
  object_points_mm->push_back(object_mm);
  camera_points_mm->push_back(camera_mm);

  const Camera& camera = *observation_.camera;
  const double focal_px = 0.5 * (camera.fx() + camera.fy());
  const double radius_px = radius_diameters_ * focal_px *
                           observation_.model->info.diameter_mm / camera_mm.z();
  std::vector<Eigen::Vector2d> drawn = {Eigen::Vector2d(col0, row0)};
  while (static_cast<int>(drawn.size()) < 3) {
    // Uniform in the disc: radius ~ R sqrt(U).
    const double r = radius_px * std::sqrt(rng.Uniform());
    const double angle = rng.Uniform(0.0, 2.0 * M_PI);
    const Eigen::Vector2d pixel(std::lround(col0 + r * std::cos(angle)),
                                std::lround(row0 + r * std::sin(angle)));
    for (const Eigen::Vector2d& other : drawn) {
      if ((pixel - other).norm() < min_separation_px_) return false;
    }
    if (!Correspondence(
            static_cast<int>(pixel.x()), static_cast<int>(pixel.y()),
            rng.UniformInt(0, num_trees - 1), &object_mm, &camera_mm)) {
      return false;
    }
    drawn.push_back(pixel);
    object_points_mm->push_back(object_mm);
    camera_points_mm->push_back(camera_mm);
  }
  return true;
}

}  // namespace posesynth

#include "posesynth/energy/consensus_energy.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// The evidence of one observation: per grid pixel with p > 0 and depth, its
// weight p, its camera point and its trees' coordinates (NaN: none).
struct Evidence {
  std::vector<double> weight;
  std::vector<Eigen::Vector3d> camera_mm;
  std::vector<Eigen::Vector3d> object_mm;  // pixel-major, num_trees each
  int num_trees = 0;
  double total_weight = 0.0;
};

Evidence GatherEvidence(const Observation& observation, int stride_px) {
  if (!observation.camera || !observation.depth_mm || !observation.prediction) {
    throw Error(
        "ConsensusEnergy: the observation needs its camera, depth and "
        "prediction");
  }
  const Camera& camera = *observation.camera;
  const cv::Mat& depth = *observation.depth_mm;
  const ObjectPrediction& prediction = *observation.prediction;
  const cv::Size size(camera.width(), camera.height());
  if (depth.type() != CV_32FC1 || depth.size() != size ||
      prediction.probability.type() != CV_32FC1 ||
      prediction.probability.size() != size) {
    throw Error("ConsensusEnergy: the depth (" + std::to_string(depth.cols) +
                "x" + std::to_string(depth.rows) + ") and the probability (" +
                std::to_string(prediction.probability.cols) + "x" +
                std::to_string(prediction.probability.rows) +
                ") must be CV_32FC1 images of the camera's size (" +
                std::to_string(size.width) + "x" + std::to_string(size.height) +
                ")");
  }
  for (const cv::Mat& coordinates : prediction.tree_coordinates_mm) {
    if (coordinates.type() != CV_32FC3 || coordinates.size() != size) {
      throw Error(
          "ConsensusEnergy: a tree's coordinates are not a CV_32FC3 image of "
          "the camera's size");
    }
  }
  Evidence evidence;
  evidence.num_trees = prediction.num_trees();
  for (int row = 0; row < size.height; row += stride_px) {
    for (int col = 0; col < size.width; col += stride_px) {
      const float p = prediction.probability.at<float>(row, col);
      const float z = depth.at<float>(row, col);
      if (!(p > 0.0f) || !(z > 0.0f) || !std::isfinite(z)) continue;
      evidence.weight.push_back(p);
      evidence.total_weight += p;
      evidence.camera_mm.push_back(
          camera.BackProject(Eigen::Vector2d(col, row), z));
      for (const cv::Mat& coordinates : prediction.tree_coordinates_mm) {
        const cv::Vec3f& y = coordinates.at<cv::Vec3f>(row, col);
        evidence.object_mm.emplace_back(y[0], y[1], y[2]);
      }
    }
  }
  return evidence;
}

// C(H) on gathered evidence.
double Unexplained(const Evidence& evidence, const Pose& pose,
                   double inlier_mm) {
  if (evidence.total_weight <= 0.0 || evidence.num_trees == 0) return 0.0;
  const Eigen::Matrix3d& rotation = pose.rotation();
  const Eigen::Vector3d& translation = pose.translation_mm();
  const double inv_tau_sq = 1.0 / (inlier_mm * inlier_mm);
  double sum = 0.0;
  for (size_t i = 0; i < evidence.weight.size(); ++i) {
    double pixel = 0.0;
    for (int t = 0; t < evidence.num_trees; ++t) {
      const Eigen::Vector3d& y = evidence.object_mm[i * evidence.num_trees + t];
      // A missing coordinate (NaN) fails the comparison: rho = 1.
      const double r_sq =
          (rotation * y + translation - evidence.camera_mm[i]).squaredNorm() *
          inv_tau_sq;
      pixel += r_sq < 1.0 ? r_sq : 1.0;
    }
    sum += evidence.weight[i] * pixel / evidence.num_trees;
  }
  return sum / evidence.total_weight;
}

}  // namespace

ConsensusEnergy::ConsensusEnergy(const ConsensusEnergyConfig& config)
    : config_(config) {
  if (!(config.inlier_mm > 0.0) || config.stride_px < 1) {
    throw Error(
        "ConsensusEnergy: the config needs inlier_mm > 0 and stride_px >= 1");
  }
}

double ConsensusEnergy::Evaluate(const Observation& observation,
                                 const Pose& pose) {
  return EvaluateBatch(observation, {pose}).front();
}

std::vector<double> ConsensusEnergy::EvaluateBatch(
    const Observation& observation, const std::vector<Pose>& poses) {
  const Evidence evidence = GatherEvidence(observation, config_.stride_px);
  std::vector<double> energies;
  energies.reserve(poses.size());
  for (const Pose& pose : poses) {
    energies.push_back(Unexplained(evidence, pose, config_.inlier_mm));
  }
  cost_.evaluations += static_cast<int64_t>(poses.size());
  return energies;
}

}  // namespace posesynth

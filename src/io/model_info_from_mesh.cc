#include "posesynth/io/model_info_from_mesh.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace posesynth {

double MeshDiameterMm(const Mesh& mesh) {
  const std::vector<Eigen::Vector3f>& points = mesh.vertices_mm;
  if (points.size() < 2) return 0.0;
  const auto farthest = [&points](const Eigen::Vector3d& from) {
    size_t best = 0;
    double best_squared = -1.0;
    for (size_t i = 0; i < points.size(); ++i) {
      const double squared = (points[i].cast<double>() - from).squaredNorm();
      if (squared > best_squared) {
        best_squared = squared;
        best = i;
      }
    }
    return best;
  };
  // A lower bound: farthest-point sweeps from an arbitrary vertex.
  size_t a = farthest(points[0].cast<double>());
  double diameter = 0.0;
  for (int sweep = 0; sweep < 4; ++sweep) {
    const size_t b = farthest(points[a].cast<double>());
    diameter = std::max(
        diameter, (points[a].cast<double>() - points[b].cast<double>()).norm());
    a = b;
  }
  // The vertices that may end a longer pair: |p - q| <= |p - c| + |q - c|
  // <= |p - c| + R for every q.
  Eigen::Vector3d min = points[0].cast<double>();
  Eigen::Vector3d max = min;
  for (const Eigen::Vector3f& p : points) {
    min = min.cwiseMin(p.cast<double>());
    max = max.cwiseMax(p.cast<double>());
  }
  const Eigen::Vector3d centre = 0.5 * (min + max);
  std::vector<double> radius(points.size());
  double max_radius = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    radius[i] = (points[i].cast<double>() - centre).norm();
    max_radius = std::max(max_radius, radius[i]);
  }
  std::vector<size_t> candidates;
  for (size_t i = 0; i < points.size(); ++i) {
    if (radius[i] + max_radius > diameter) candidates.push_back(i);
  }
  // Farthest from the centre first: a pair (i, j) is no longer than
  // radius_i + radius_j, which falls along both loops.
  std::sort(candidates.begin(), candidates.end(),
            [&radius](size_t i, size_t j) { return radius[i] > radius[j]; });
  for (size_t i = 0; i < candidates.size(); ++i) {
    const double r_i = radius[candidates[i]];
    if (i + 1 < candidates.size() &&
        r_i + radius[candidates[i + 1]] <= diameter) {
      break;
    }
    const Eigen::Vector3d p = points[candidates[i]].cast<double>();
    for (size_t j = i + 1; j < candidates.size(); ++j) {
      if (r_i + radius[candidates[j]] <= diameter) break;
      diameter =
          std::max(diameter, (points[candidates[j]].cast<double>() - p).norm());
    }
  }
  return diameter;
}

ModelInfo ModelInfoFromMesh(const Mesh& mesh) {
  ModelInfo info;
  info.diameter_mm = MeshDiameterMm(mesh);
  if (mesh.vertices_mm.empty()) return info;
  Eigen::Vector3d min = mesh.vertices_mm[0].cast<double>();
  Eigen::Vector3d max = min;
  for (const Eigen::Vector3f& p : mesh.vertices_mm) {
    min = min.cwiseMin(p.cast<double>());
    max = max.cwiseMax(p.cast<double>());
  }
  info.min_mm = min;
  info.size_mm = max - min;
  return info;
}

}  // namespace posesynth

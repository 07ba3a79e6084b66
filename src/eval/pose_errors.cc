#include "posesynth/eval/pose_errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// The model vertices (object frame, mm) as nanoflann's dataset.
struct VertexCloud {
  Eigen::Matrix3Xd vertices_mm;

  size_t kdtree_get_point_count() const { return vertices_mm.cols(); }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return vertices_mm(dim, index);
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;
  }
};

using VertexTree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, VertexCloud>, VertexCloud, 3>;

// max_x |A x + b|^2 over the columns x of `points`; stops early (returning a
// value >= stop_squared) once it reaches stop_squared.
double MaxSquaredDistance(const Eigen::Matrix3Xd& points,
                          const Eigen::Matrix3d& a, const Eigen::Vector3d& b,
                          double stop_squared) {
  double max_squared = 0.0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    max_squared = std::max(max_squared, (a * points.col(i) + b).squaredNorm());
    if (max_squared >= stop_squared) break;
  }
  return max_squared;
}

// mean_x |A x + b| over the columns x of `points`.
double MeanDistance(const Eigen::Matrix3Xd& points, const Eigen::Matrix3d& a,
                    const Eigen::Vector3d& b) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    sum += (a * points.col(i) + b).norm();
  }
  return sum / static_cast<double>(points.cols());
}

}  // namespace

struct PoseErrors::Impl {
  VertexCloud cloud;
  std::unique_ptr<VertexTree> tree;
  std::vector<Pose> symmetries;
  double diameter_mm = 0.0;
  bool uses_adds = false;
};

PoseErrors::PoseErrors(const ObjectModel& model)
    : impl_(std::make_unique<Impl>()) {
  const std::string what =
      "PoseErrors (obj_id " + std::to_string(model.obj_id) + "): ";
  if (model.mesh.vertices_mm.empty()) {
    throw Error(what + "the model has no vertices");
  }
  if (!(model.info.diameter_mm > 0.0) ||
      !std::isfinite(model.info.diameter_mm)) {
    throw Error(what + "models_info diameter must be positive, got " +
                std::to_string(model.info.diameter_mm));
  }
  const auto& vertices = model.mesh.vertices_mm;
  impl_->cloud.vertices_mm.resize(3,
                                  static_cast<Eigen::Index>(vertices.size()));
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      throw Error(what + "vertex " + std::to_string(i) + " is not finite");
    }
    impl_->cloud.vertices_mm.col(static_cast<Eigen::Index>(i)) =
        vertices[i].cast<double>();
  }
  impl_->tree = std::make_unique<VertexTree>(
      3, impl_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  impl_->symmetries = SymmetryTransformations(model.info);
  impl_->diameter_mm = model.info.diameter_mm;
  impl_->uses_adds = model.info.IsSymmetric();
}

PoseErrors::~PoseErrors() = default;
PoseErrors::PoseErrors(PoseErrors&&) noexcept = default;
PoseErrors& PoseErrors::operator=(PoseErrors&&) noexcept = default;

// ADD = mean_x |(R_e - R_g) x + (t_e - t_g)|.
double PoseErrors::AddMm(const Pose& estimate, const Pose& truth) const {
  return MeanDistance(impl_->cloud.vertices_mm,
                      estimate.rotation() - truth.rotation(),
                      estimate.translation_mm() - truth.translation_mm());
}

// ADD-S = mean_x min_y |q_x - y| with q_x = H_e^-1 H_g x, the nearest vertex y
// from the k-d tree over the vertices.
double PoseErrors::AddsMm(const Pose& estimate, const Pose& truth) const {
  const Pose relative = estimate.Inverse() * truth;
  const Eigen::Matrix3Xd& vertices = impl_->cloud.vertices_mm;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < vertices.cols(); ++i) {
    const Eigen::Vector3d query = relative * Eigen::Vector3d(vertices.col(i));
    uint32_t nearest = 0;
    double distance_squared = 0.0;
    impl_->tree->knnSearch(query.data(), 1, &nearest, &distance_squared);
    sum += std::sqrt(distance_squared);
  }
  return sum / static_cast<double>(vertices.cols());
}

// MSSD = min_S max_x |H_e x - H_g S x|; H_g S = (R_g R_S, R_g t_S + t_g).
double PoseErrors::MssdMm(const Pose& estimate, const Pose& truth) const {
  double best_squared = std::numeric_limits<double>::infinity();
  for (const Pose& symmetry : impl_->symmetries) {
    const Pose truth_symmetric = truth * symmetry;
    best_squared = std::min(
        best_squared,
        MaxSquaredDistance(
            impl_->cloud.vertices_mm,
            estimate.rotation() - truth_symmetric.rotation(),
            estimate.translation_mm() - truth_symmetric.translation_mm(),
            best_squared));
  }
  return std::sqrt(best_squared);
}

// MSPD = min_S max_x |pi(H_e x) - pi(H_g S x)| with the pinhole projection
// pi(X) = (fx X_x / X_z + cx, fy X_y / X_z + cy).
double PoseErrors::MspdPx(const Pose& estimate, const Pose& truth,
                          const Camera& camera) const {
  const Eigen::Matrix3Xd& vertices = impl_->cloud.vertices_mm;
  const auto project = [&camera](const Eigen::Vector3d& point) {
    return Eigen::Vector2d(camera.fx() * point.x() / point.z() + camera.cx(),
                           camera.fy() * point.y() / point.z() + camera.cy());
  };
  Eigen::Matrix2Xd projected_estimate(2, vertices.cols());
  for (Eigen::Index i = 0; i < vertices.cols(); ++i) {
    projected_estimate.col(i) =
        project(estimate * Eigen::Vector3d(vertices.col(i)));
  }
  double best_squared = std::numeric_limits<double>::infinity();
  for (const Pose& symmetry : impl_->symmetries) {
    const Pose truth_symmetric = truth * symmetry;
    double max_squared = 0.0;
    for (Eigen::Index i = 0; i < vertices.cols(); ++i) {
      const Eigen::Vector2d projected_truth =
          project(truth_symmetric * Eigen::Vector3d(vertices.col(i)));
      max_squared =
          std::max(max_squared,
                   (projected_estimate.col(i) - projected_truth).squaredNorm());
      if (max_squared >= best_squared) break;  // cannot lower the minimum
    }
    best_squared = std::min(best_squared, max_squared);
  }
  return std::sqrt(best_squared);
}

// re = arccos((trace(R_e R_g^T) - 1) / 2), the cosine clamped to [-1, 1].
double PoseErrors::RotationErrorDeg(const Pose& estimate, const Pose& truth) {
  const double cosine =
      0.5 *
      ((estimate.rotation() * truth.rotation().transpose()).trace() - 1.0);
  return std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / M_PI;
}

double PoseErrors::TranslationErrorMm(const Pose& estimate, const Pose& truth) {
  return (estimate.translation_mm() - truth.translation_mm()).norm();
}

double PoseErrors::CriterionErrorMm(const Pose& estimate,
                                    const Pose& truth) const {
  return impl_->uses_adds ? AddsMm(estimate, truth) : AddMm(estimate, truth);
}

bool PoseErrors::IsCorrect(const Pose& estimate, const Pose& truth) const {
  return IsCorrect(estimate, truth, kPaperCorrectFractionOfDiameter);
}

bool PoseErrors::IsCorrect(const Pose& estimate, const Pose& truth,
                           double fraction_of_diameter) const {
  return CriterionErrorMm(estimate, truth) <
         fraction_of_diameter * impl_->diameter_mm;
}

bool PoseErrors::uses_adds() const { return impl_->uses_adds; }
double PoseErrors::diameter_mm() const { return impl_->diameter_mm; }
int PoseErrors::num_vertices() const {
  return static_cast<int>(impl_->cloud.vertices_mm.cols());
}
const std::vector<Pose>& PoseErrors::symmetries() const {
  return impl_->symmetries;
}

}  // namespace posesynth

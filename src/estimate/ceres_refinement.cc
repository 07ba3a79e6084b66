#include "posesynth/estimate/ceres_refinement.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/iteration_callback.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "posesynth/core/comma_list.h"
#include "posesynth/core/error.h"

namespace posesynth {

namespace {

using AmbientByTangent = Eigen::Matrix<double, kPoseParameterSize,
                                       kPoseTangentSize, Eigen::RowMajor>;
using TangentByAmbient = Eigen::Matrix<double, kPoseTangentSize,
                                       kPoseParameterSize, Eigen::RowMajor>;

// Ends the solve once the evaluation budget cannot pay for another gradient.
class BudgetCallback final : public ceres::IterationCallback {
 public:
  explicit BudgetCallback(const StencilEnergyFunction& function)
      : function_(function) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary&) override {
    return function_.remaining_evaluations() < function_.gradient_evaluations()
               ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
               : ceres::SOLVER_CONTINUE;
  }

 private:
  const StencilEnergyFunction& function_;
};

}  // namespace

void CeresRefinementOptions::Validate() const {
  if (max_iterations < 1)
    throw Error("CeresRefinementOptions: max_iterations must be >= 1");
  if (std::all_of(fixed_axes.begin(), fixed_axes.end(),
                  [](bool fixed) { return fixed; })) {
    throw Error("CeresRefinementOptions: every tangent axis is fixed");
  }
  const int gradient = StencilEnergyFunction::GradientEvaluations(fixed_axes);
  if (max_energy_evaluations < gradient) {
    throw Error("CeresRefinementOptions: max_energy_evaluations must be >= " +
                std::to_string(gradient) + " (one pose and its " +
                std::to_string(gradient - 1) + "-pose stencil)");
  }
  if (!(stencil_step_px > 0.0) || !std::isfinite(stencil_step_px))
    throw Error("CeresRefinementOptions: stencil_step_px must be > 0");
  if (lbfgs_rank < 1)
    throw Error("CeresRefinementOptions: lbfgs_rank must be >= 1");
  if (!(function_tolerance >= 0.0))
    throw Error("CeresRefinementOptions: function_tolerance must be >= 0");
}

TangentAxisMask ParseTangentAxes(const std::string& list) {
  TangentAxisMask mask{};
  for (const std::string& name : SplitCommas(list)) {
    if (name.empty()) continue;
    const auto axis =
        std::find(kTangentAxisNames.begin(), kTangentAxisNames.end(), name);
    if (axis == kTangentAxisNames.end()) {
      throw Error("tangent axis '" + name +
                  "' is not one of rx, ry, rz, tx, ty, tz");
    }
    mask[axis - kTangentAxisNames.begin()] = true;
  }
  return mask;
}

Vector6d PixelScaleTangentSteps(const Camera& camera, const Pose& pose,
                                double diameter_mm) {
  const double z = pose.translation_mm().z();
  if (!(z > 0.0)) {
    throw Error("PixelScaleTangentSteps: pose has t_z = " + std::to_string(z) +
                " mm, not in front of the camera");
  }
  if (!(diameter_mm > 0.0)) {
    throw Error("PixelScaleTangentSteps: object diameter must be > 0, got " +
                std::to_string(diameter_mm));
  }
  const double f = 0.5 * (camera.fx() + camera.fy());
  const double radius_mm = 0.5 * diameter_mm;
  const double half_angle_rad = 0.5 * z / (f * radius_mm);
  Vector6d steps;
  steps << half_angle_rad, half_angle_rad, half_angle_rad, z / f, z / f,
      z * z / (f * (radius_mm + pose.translation_mm().head<2>().norm()));
  return steps;
}

ScaledSo3R3Manifold::ScaledSo3R3Manifold(const Vector6d& scale)
    : scale_(scale) {
  for (int i = 0; i < kPoseTangentSize; ++i) {
    if (!(scale[i] > 0.0) || !std::isfinite(scale[i]))
      throw Error("ScaledSo3R3Manifold: every tangent scale must be > 0");
  }
}

bool ScaledSo3R3Manifold::Plus(const double* x, const double* u,
                               double* x_plus_u) const {
  const Vector6d delta = scale_.cwiseProduct(Eigen::Map<const Vector6d>(u));
  return so3_r3_.Plus(x, delta.data(), x_plus_u);
}

bool ScaledSo3R3Manifold::PlusJacobian(const double* x,
                                       double* jacobian) const {
  if (!so3_r3_.PlusJacobian(x, jacobian)) return false;
  Eigen::Map<AmbientByTangent> j(jacobian);
  j = j * scale_.asDiagonal();
  return true;
}

bool ScaledSo3R3Manifold::Minus(const double* y, const double* x,
                                double* y_minus_x) const {
  if (!so3_r3_.Minus(y, x, y_minus_x)) return false;
  Eigen::Map<Vector6d> u(y_minus_x);
  u = u.cwiseQuotient(scale_);
  return true;
}

bool ScaledSo3R3Manifold::MinusJacobian(const double* x,
                                        double* jacobian) const {
  if (!so3_r3_.MinusJacobian(x, jacobian)) return false;
  Eigen::Map<TangentByAmbient> j(jacobian);
  j = scale_.cwiseInverse().asDiagonal() * j;
  return true;
}

StencilEnergyFunction::StencilEnergyFunction(const Observation& observation,
                                             Energy& energy,
                                             const Vector6d& tangent_scale,
                                             double stencil_step,
                                             int max_energy_evaluations,
                                             const TangentAxisMask& fixed_axes)
    : observation_(observation),
      energy_(energy),
      manifold_(tangent_scale),
      stencil_step_(stencil_step),
      max_energy_evaluations_(max_energy_evaluations),
      fixed_axes_(fixed_axes),
      gradient_evaluations_(GradientEvaluations(fixed_axes)) {
  if (!(stencil_step > 0.0))
    throw Error("StencilEnergyFunction: stencil step must be > 0");
  best_.energy = std::numeric_limits<double>::infinity();
}

int StencilEnergyFunction::GradientEvaluations(
    const TangentAxisMask& fixed_axes) {
  return 1 + 2 * static_cast<int>(
                     std::count(fixed_axes.begin(), fixed_axes.end(), false));
}

bool StencilEnergyFunction::Evaluate(const double* parameters, double* cost,
                                     double* gradient) const {
  const double norm = Eigen::Map<const Eigen::Vector4d>(parameters).norm();
  max_norm_error_ = std::max(max_norm_error_, std::abs(norm - 1.0));

  const int needed = gradient == nullptr ? 1 : gradient_evaluations_;
  if (energy_evaluations_ + needed > max_energy_evaluations_) return false;

  // Pose 0 is x; then Plus(x, +h e_i), Plus(x, -h e_i) for each free axis
  // i in order.
  std::vector<Pose> poses;
  poses.reserve(needed);
  poses.push_back(PoseFromParameters(parameters));
  if (gradient != nullptr) {
    for (int i = 0; i < kPoseTangentSize; ++i) {
      if (fixed_axes_[i]) continue;
      for (const double sign : {1.0, -1.0}) {
        Vector6d u = Vector6d::Zero();
        u[i] = sign * stencil_step_;
        PoseParameters moved;
        if (!manifold_.Plus(parameters, u.data(), moved.data())) return false;
        poses.push_back(PoseFromParameters(moved.data()));
      }
    }
  }
  const std::vector<double> energies =
      energy_.EvaluateBatch(observation_, poses);
  energy_evaluations_ += static_cast<int>(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    if (energies[k] < best_.energy) best_ = {poses[k], energies[k]};
  }
  if (!std::isfinite(energies[0])) return false;
  *cost = energies[0];
  if (gradient == nullptr) return true;

  Vector6d tangent_gradient = Vector6d::Zero();
  size_t stencil = 1;
  for (int i = 0; i < kPoseTangentSize; ++i) {
    if (fixed_axes_[i]) continue;
    const double plus = energies[stencil], minus = energies[stencil + 1];
    stencil += 2;
    if (!std::isfinite(plus) || !std::isfinite(minus)) return false;
    tangent_gradient[i] = (plus - minus) / (2.0 * stencil_step_);
  }
  // GradientProblem maps the ambient gradient a to J^T a; a = J (J^T J)^-1 g
  // gives back g.
  AmbientByTangent j;
  if (!manifold_.PlusJacobian(parameters, j.data())) return false;
  const Eigen::Matrix<double, kPoseTangentSize, kPoseTangentSize> jtj =
      j.transpose() * j;
  Eigen::Map<Eigen::Matrix<double, kPoseParameterSize, 1>> ambient_gradient(
      gradient);
  ambient_gradient = j * jtj.ldlt().solve(tangent_gradient);
  return true;
}

CeresRefinement::CeresRefinement(const CeresRefinementOptions& options)
    : options_(options) {
  options_.Validate();
}

CeresRefinementResult CeresRefinement::Refine(const Observation& observation,
                                              Energy& energy,
                                              const ScoredPose& start) const {
  if (observation.model == nullptr)
    throw Error("CeresRefinement: observation has no object model");
  if (observation.camera == nullptr)
    throw Error("CeresRefinement: observation has no camera");
  CeresRefinementResult result;
  result.pose = start;
  if (!(start.pose.translation_mm().z() > 0.0)) {
    result.solver_report = "start pose behind the camera; not refined";
    return result;
  }
  const Vector6d scale = PixelScaleTangentSteps(
      *observation.camera, start.pose, observation.model->info.diameter_mm);

  // GradientProblem owns the function and the manifold.
  auto* function = new StencilEnergyFunction(
      observation, energy, scale, options_.stencil_step_px,
      options_.max_energy_evaluations, options_.fixed_axes);
  ceres::GradientProblem problem(function, new ScaledSo3R3Manifold(scale));

  BudgetCallback callback(*function);
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.line_search_type = ceres::WOLFE;
  solver_options.max_lbfgs_rank = options_.lbfgs_rank;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.function_tolerance = options_.function_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.callbacks.push_back(&callback);

  PoseParameters parameters = PoseToParameters(start.pose);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, problem, parameters.data(), &summary);

  result.energy_evaluations = function->energy_evaluations();
  result.iterations =
      std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  result.max_quaternion_norm_error = function->max_quaternion_norm_error();
  result.solver_report = summary.BriefReport();
  if (function->best().energy < start.energy) {
    result.pose = function->best();
    result.improved = true;
  }
  return result;
}

}  // namespace posesynth

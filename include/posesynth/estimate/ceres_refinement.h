#pragma once

#include <ceres/first_order_function.h>
#include <ceres/manifold.h>

#include <array>
#include <string>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/core/se3.h"
#include "posesynth/core/so3_r3_manifold.h"
#include "posesynth/energy/energy.h"
#include "posesynth/estimate/scored_pose.h"

namespace posesynth {

// Continuous local refinement of an energy E(H, x) on SE(3) with Ceres'
// GradientProblemSolver (L-BFGS, Wolfe line search). Krull et al. 2015,
// Sec. 5 ("Discussion of Failure Cases") observe estimates whose energy is
// higher than that of the ground truth: failures of the optimiser, which the
// discrete schemes (RANSAC, inlier re-estimation) leave. This stage descends
// E itself from a hypothesis.
//
// Parameterisation. The pose is one parameter block of 7 doubles,
// PoseToParameters(H) = (q_x, q_y, q_z, q_w, t_mm), on So3R3Manifold
// (SO(3) x R^3, Ceres' EigenQuaternionManifold x EuclideanManifold<3>):
//   Plus(x, d) = ([cos|w|, sin|w| w/|w|] * q,  t + v),   d = (w, v),
// i.e. R' = exp(2 w) R (a rotation by 2|w| rad about the camera axis w/|w|,
// about the object origin) and t' = t + v (camera frame, mm).
//
// Pixel-scaled tangent. An energy that renders the model is piecewise
// constant at pixel scale, and the motions that change it by one pixel differ
// widely: at z = 800 mm, f = 573 px, r = 50 mm one pixel is 1.4 mm sideways,
// 22 mm in depth and 0.028 rad (1.6 deg) of rotation. So the solver works in
// the tangent coordinates u = S^-1 d, S = diag(s_i), in which a unit step in
// any coordinate moves the silhouette by about one pixel (camera focal length
// f = (fx + fy)/2, object radius r = diameter/2, depth z = t_z):
//   lateral t_x, t_y:  f dx / z = 1 px        =>  s = z / f          mm
//   depth t_z:         f rho dz / z^2 = 1 px  =>  s = z^2 / (f rho)  mm,
//                      rho = r + |(t_x, t_y)|, the farthest the object's
//                      points lie from the optical axis
//   rotation:          f r da / z = 1 px      =>  da = z / (f r)     rad,
//                      s = da / 2 (Ceres' half-angle units)
// (ScaledSo3R3Manifold). S is fixed at the start pose of each refinement; its
// diagonal also preconditions L-BFGS, whose raw Hessian in (rad, mm) would be
// conditioned like (z/r)^2 ~ 1e2 between lateral and depth motion and far
// worse between rotation and translation.
//
// Derivatives. Ceres 2.1's NumericDiffFirstOrderFunction differentiates in
// the ambient space (the 7 quaternion/translation numbers) with a step
// relative to each value (max(sqrt(eps), |x_j| * relative_step_size)): steps
// of 1e-6 mm or of an un-normalised quaternion, far below a pixel, which see
// zero or a jump of a piecewise-constant energy, and which cannot be batched.
// So StencilEnergyFunction differentiates in the scaled tangent space with
// absolute steps h (stencil_step_px, about one pixel):
//   g_i = (E(Plus(x, h e_i)) - E(Plus(x, -h e_i))) / (2 h),  i = 1..6,
// the 12 stencil poses (and x itself) scored in one Energy::EvaluateBatch.
// GradientProblem multiplies the ambient gradient it is given by the
// manifold's PlusJacobian J (7x6) to get the tangent gradient, so the function
// returns the ambient gradient J (J^T J)^-1 g, for which J^T (J (J^T J)^-1 g)
// = g exactly.
//
// Bounds. The function counts every pose it scores and refuses (returns
// false) an evaluation that would exceed max_energy_evaluations; an
// IterationCallback ends the solve when the rest of the budget cannot pay
// for another gradient. It remembers the lowest-energy pose it scored
// (iterate, line-search trial or stencil pose); that pose is the result, and
// the start is kept unless it is strictly lower.
//
// Fixed axes. An axis in fixed_axes is not refined: its stencil pair is not
// scored and g_i = 0, so every L-BFGS direction (a combination of gradients
// and past steps) has no component along it. A fixed translation axis keeps
// its start value exactly (tz: t_z); a fixed rotation axis up to the
// composition of successive rotations about the others. For an energy
// whose minimum is measured off the truth along an axis
// (docs/cnn_energy_probe.md: the learned energies' lies behind it in depth).
// The tangent axes: rotation about the camera's x, y, z, then translation
// along them.
constexpr std::array<const char*, kPoseTangentSize> kTangentAxisNames = {
    "rx", "ry", "rz", "tx", "ty", "tz"};
using TangentAxisMask = std::array<bool, kPoseTangentSize>;
// The mask of a comma-separated list of kTangentAxisNames ("" none). Throws
// posesynth::Error naming an unknown axis.
TangentAxisMask ParseTangentAxes(const std::string& list);

struct CeresRefinementOptions {
  int max_iterations = 10;           // L-BFGS iterations
  int max_energy_evaluations = 200;  // poses scored, stencil included
  double stencil_step_px = 1.0;      // h above, in pixels of motion
  int lbfgs_rank = 6;
  double function_tolerance = 1e-6;  // Ceres: |dE| / |E|
  TangentAxisMask fixed_axes{};      // none: all six refined

  // Throws posesynth::Error naming the bad option (also: every axis fixed).
  void Validate() const;
};

// The tangent steps s_i above (rotation in Ceres' half-angle units, then
// translation in mm) for one pixel of motion. Throws posesynth::Error for a
// pose with t_z <= 0 or a non-positive diameter.
Vector6d PixelScaleTangentSteps(const Camera& camera, const Pose& pose,
                                double diameter_mm);

// So3R3Manifold M with its tangent scaled by S = diag(scale):
//   Plus(x, u) = M.Plus(x, S u),   Minus(y, x) = S^-1 M.Minus(y, x).
class ScaledSo3R3Manifold final : public ceres::Manifold {
 public:
  explicit ScaledSo3R3Manifold(const Vector6d& scale);  // scale_i > 0

  int AmbientSize() const override { return kPoseParameterSize; }
  int TangentSize() const override { return kPoseTangentSize; }
  bool Plus(const double* x, const double* u, double* x_plus_u) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

  const Vector6d& scale() const { return scale_; }

 private:
  So3R3Manifold so3_r3_;
  Vector6d scale_;
};

// E(H, x) as a Ceres first-order function of the 7 pose parameters, with the
// central-difference tangent gradient described above. Not thread-safe (it
// uses one Energy).
class StencilEnergyFunction final : public ceres::FirstOrderFunction {
 public:
  StencilEnergyFunction(const Observation& observation, Energy& energy,
                        const Vector6d& tangent_scale, double stencil_step,
                        int max_energy_evaluations,
                        const TangentAxisMask& fixed_axes = {});

  bool Evaluate(const double* parameters, double* cost,
                double* gradient) const override;
  int NumParameters() const override { return kPoseParameterSize; }

  // Poses one gradient scores: x and two per free axis (13 with none
  // fixed).
  static int GradientEvaluations(const TangentAxisMask& fixed_axes);
  int gradient_evaluations() const { return gradient_evaluations_; }

  int energy_evaluations() const { return energy_evaluations_; }
  int remaining_evaluations() const {
    return max_energy_evaluations_ - energy_evaluations_;
  }
  // The lowest-energy pose scored so far (energy +inf before the first).
  const ScoredPose& best() const { return best_; }
  // max | |q| - 1 | over the parameters the solver asked for.
  double max_quaternion_norm_error() const { return max_norm_error_; }

 private:
  const Observation& observation_;
  Energy& energy_;
  ScaledSo3R3Manifold manifold_;
  double stencil_step_;
  int max_energy_evaluations_;
  TangentAxisMask fixed_axes_;
  int gradient_evaluations_;
  mutable int energy_evaluations_ = 0;
  mutable ScoredPose best_;
  mutable double max_norm_error_ = 0.0;
};

struct CeresRefinementResult {
  ScoredPose pose;  // the start, or a pose of strictly lower energy
  bool improved = false;
  int energy_evaluations = 0;  // poses scored by this refinement
  int iterations = 0;          // L-BFGS iterations Ceres reports
  double max_quaternion_norm_error = 0.0;
  std::string solver_report;  // Ceres' BriefReport()
};

// The Ceres stage: refines one start pose. Stateless apart from its options,
// so one instance serves many threads (each with its own Energy).
class CeresRefinement {
 public:
  explicit CeresRefinement(const CeresRefinementOptions& options);

  CeresRefinementResult Refine(const Observation& observation, Energy& energy,
                               const ScoredPose& start) const;
  const CeresRefinementOptions& options() const { return options_; }

 private:
  CeresRefinementOptions options_;
};

}  // namespace posesynth

#include "posesynth/estimate/ceres_refinement.h"

#include <ceres/gradient_problem.h>
#include <ceres/numeric_diff_first_order_function.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "posesynth/core/error.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"
#include "posesynth/core/se3.h"

namespace posesynth {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDiameterMm = 100.0;

// Points on the sphere of radius diameter / 2 about the object origin: the
// object of the toy energy.
std::vector<Eigen::Vector3d> SpherePoints(int count, Rng& rng) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    points.push_back(0.5 * kDiameterMm * p.normalized());
  }
  return points;
}

// A smooth energy on SE(3) with its unique minimum 0 at `truth`:
//   E(H) = mean_k |H x_k - H* x_k|^2 / (1 mm^2),
// which, like a rendered energy, counts evaluations and records batch sizes.
class ToyEnergy : public Energy {
 public:
  ToyEnergy(const Pose& truth, std::vector<Eigen::Vector3d> points)
      : truth_(truth), points_(std::move(points)) {}

  double Evaluate(const Observation&, const Pose& pose) override {
    ++cost_.evaluations;
    double sum = 0.0;
    for (const Eigen::Vector3d& x : points_)
      sum += (pose * x - truth_ * x).squaredNorm();
    return sum / points_.size();
  }
  std::vector<double> EvaluateBatch(const Observation& observation,
                                    const std::vector<Pose>& poses) override {
    batch_sizes.push_back(static_cast<int>(poses.size()));
    return Energy::EvaluateBatch(observation, poses);
  }

  std::vector<int> batch_sizes;

 private:
  Pose truth_;
  std::vector<Eigen::Vector3d> points_;
};

// The toy energy, but -1 at exactly one pose: no pose the solver reaches is
// lower than that start.
class SpikedEnergy : public ToyEnergy {
 public:
  SpikedEnergy(const Pose& truth, std::vector<Eigen::Vector3d> points,
               const Pose& spike)
      : ToyEnergy(truth, std::move(points)), spike_(spike) {}
  double Evaluate(const Observation& observation, const Pose& pose) override {
    const double e = ToyEnergy::Evaluate(observation, pose);
    const bool at_spike =
        (pose.rotation() - spike_.rotation()).norm() < 1e-12 &&
        (pose.translation_mm() - spike_.translation_mm()).norm() < 1e-9;
    return at_spike ? -1.0 : e;
  }

 private:
  Pose spike_;
};

// The pose `truth` moved by angle_deg about a random axis and by
// offset_mm in a random direction.
Pose Perturbed(const Pose& truth, double angle_deg, double offset_mm,
               Rng& rng) {
  Eigen::Vector3d axis(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  Eigen::Vector3d direction(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  return Pose(
      SO3Exp(axis.normalized() * angle_deg * kPi / 180.0) * truth.rotation(),
      truth.translation_mm() + offset_mm * direction.normalized());
}

class CeresRefinementTest : public ::testing::Test {
 protected:
  CeresRefinementTest()
      : camera_(572.4, 573.6, 325.3, 242.0, 640, 480),
        rng_(11),
        truth_(RandomRotation(rng_), Eigen::Vector3d(40.0, -30.0, 800.0)),
        points_(SpherePoints(64, rng_)) {
    model_.obj_id = 1;
    model_.info.diameter_mm = kDiameterMm;
    observation_.camera = &camera_;
    observation_.model = &model_;
  }

  ScoredPose Scored(Energy& energy, const Pose& pose) {
    return {pose, energy.Evaluate(observation_, pose)};
  }

  Camera camera_;
  Rng rng_;
  Pose truth_;
  std::vector<Eigen::Vector3d> points_;
  ObjectModel model_;
  Observation observation_;
};

TEST_F(CeresRefinementTest, TangentStepsMoveTheSilhouetteByAboutOnePixel) {
  const Vector6d steps = PixelScaleTangentSteps(camera_, truth_, kDiameterMm);
  const So3R3Manifold manifold;
  const PoseParameters x = PoseToParameters(truth_);
  for (int i = 0; i < kPoseTangentSize; ++i) {
    Vector6d delta = Vector6d::Zero();
    delta[i] = steps[i];
    PoseParameters moved;
    ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), moved.data()));
    const Pose pose = PoseFromParameters(moved.data());
    double max_px = 0.0;
    for (const Eigen::Vector3d& p : points_) {
      max_px = std::max(
          max_px,
          (camera_.Project(pose * p) - camera_.Project(truth_ * p)).norm());
    }
    // The object's points reach the radius only approximately, and depth
    // and tilt alter the projection slightly.
    EXPECT_GT(max_px, 0.7) << "tangent coordinate " << i;
    EXPECT_LT(max_px, 1.3) << "tangent coordinate " << i;
  }
}

TEST_F(CeresRefinementTest, StepsRejectPoseBehindCameraAndBadDiameter) {
  const Pose behind(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -5));
  EXPECT_THROW(PixelScaleTangentSteps(camera_, behind, kDiameterMm), Error);
  EXPECT_THROW(PixelScaleTangentSteps(camera_, truth_, 0.0), Error);
}

TEST_F(CeresRefinementTest, ScaledManifoldJacobianMatchesPlus) {
  Vector6d scale;
  scale << 0.002, 0.003, 0.004, 1.5, 2.0, 20.0;
  const ScaledSo3R3Manifold manifold(scale);
  const PoseParameters x = PoseToParameters(truth_);
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> jacobian;
  ASSERT_TRUE(manifold.PlusJacobian(x.data(), jacobian.data()));
  const double h = 1e-6;
  for (int i = 0; i < kPoseTangentSize; ++i) {
    Vector6d u = Vector6d::Zero();
    PoseParameters plus, minus;
    u[i] = h;
    ASSERT_TRUE(manifold.Plus(x.data(), u.data(), plus.data()));
    u[i] = -h;
    ASSERT_TRUE(manifold.Plus(x.data(), u.data(), minus.data()));
    for (int a = 0; a < kPoseParameterSize; ++a) {
      EXPECT_NEAR(jacobian(a, i), (plus[a] - minus[a]) / (2 * h),
                  1e-6 * (1.0 + std::abs(jacobian(a, i))));
    }
  }
  // Minus undoes Plus in scaled units.
  Vector6d u;
  u << 0.3, -0.2, 0.5, 1.0, -2.0, 0.7;
  PoseParameters y;
  ASSERT_TRUE(manifold.Plus(x.data(), u.data(), y.data()));
  Vector6d back;
  ASSERT_TRUE(manifold.Minus(y.data(), x.data(), back.data()));
  EXPECT_LT((back - u).norm(), 1e-9);
}

// The functor of Ceres' own numeric differentiation in the ambient space:
// the reference for the stencil's tangent gradient on a smooth energy.
struct AmbientToyFunctor {
  ToyEnergy* energy;
  const Observation* observation;
  bool operator()(const double* parameters, double* cost) const {
    *cost = energy->Evaluate(*observation, PoseFromParameters(parameters));
    return true;
  }
};

TEST_F(CeresRefinementTest, StencilGradientEqualsCeresNumericGradient) {
  ToyEnergy energy(truth_, points_);
  const Pose at = Perturbed(truth_, 7.0, 12.0, rng_);
  const Vector6d scale = PixelScaleTangentSteps(camera_, at, kDiameterMm);

  // A small stencil step: on a smooth energy both must agree closely.
  ceres::GradientProblem stencil(
      new StencilEnergyFunction(observation_, energy, scale, 1e-3, 1000),
      new ScaledSo3R3Manifold(scale));
  ceres::NumericDiffOptions options;
  options.relative_step_size = 1e-7;
  ceres::GradientProblem reference(
      new ceres::NumericDiffFirstOrderFunction<AmbientToyFunctor,
                                               ceres::CENTRAL, 7>(
          new AmbientToyFunctor{&energy, &observation_}, ceres::TAKE_OWNERSHIP,
          options),
      new ScaledSo3R3Manifold(scale));

  const PoseParameters x = PoseToParameters(at);
  double cost_stencil = 0.0, cost_reference = 0.0;
  Vector6d gradient_stencil, gradient_reference;
  ASSERT_TRUE(
      stencil.Evaluate(x.data(), &cost_stencil, gradient_stencil.data()));
  ASSERT_TRUE(
      reference.Evaluate(x.data(), &cost_reference, gradient_reference.data()));
  EXPECT_DOUBLE_EQ(cost_stencil, cost_reference);
  ASSERT_GT(gradient_reference.norm(), 1.0);
  EXPECT_LT((gradient_stencil - gradient_reference).norm(),
            1e-4 * gradient_reference.norm())
      << "stencil " << gradient_stencil.transpose() << "\nceres "
      << gradient_reference.transpose();
}

TEST_F(CeresRefinementTest, ConvergesToTheMinimumOfASmoothEnergy) {
  CeresRefinementOptions options;
  options.max_iterations = 50;
  options.max_energy_evaluations = 1000;
  options.function_tolerance = 1e-12;
  const CeresRefinement refinement(options);
  for (const auto& [angle_deg, offset_mm] :
       std::vector<std::pair<double, double>>{{5.0, 10.0}, {25.0, 40.0}}) {
    ToyEnergy energy(truth_, points_);
    const ScoredPose start =
        Scored(energy, Perturbed(truth_, angle_deg, offset_mm, rng_));
    const CeresRefinementResult result =
        refinement.Refine(observation_, energy, start);
    EXPECT_TRUE(result.improved);
    EXPECT_LT(result.pose.energy, start.energy);
    EXPECT_LT(
        RotationAngleBetween(result.pose.pose.rotation(), truth_.rotation()) *
            180.0 / kPi,
        0.05)
        << result.solver_report;
    EXPECT_LT(
        (result.pose.pose.translation_mm() - truth_.translation_mm()).norm(),
        0.1)
        << result.solver_report;
    EXPECT_LT(result.max_quaternion_norm_error, 1e-9);
    // Every gradient came as one batch of x and its 12 stencil poses.
    int stencil_batches = 0;
    for (int size : energy.batch_sizes) {
      EXPECT_TRUE(size == 1 || size == 13) << size;
      stencil_batches += size == 13;
    }
    EXPECT_GE(stencil_batches, 2);
  }
}

TEST_F(CeresRefinementTest, AFixedAxisStaysAtTheStartAndTheRestConverge) {
  // Depth fixed 12 mm off the truth: t_z never moves, and rotation and
  // lateral position still reach the truth's. On points whose mean is the
  // origin, E = mean |(R - R*) x|^2 + |t - t*|^2 (the cross term
  // 2 (t - t*)^T (R - R*) mean(x) vanishes), so with t_z fixed its minimum
  // is R*, t*_x, t*_y.
  std::vector<Eigen::Vector3d> centred = points_;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : centred) mean += x / centred.size();
  for (Eigen::Vector3d& x : centred) x -= mean;
  CeresRefinementOptions options;
  options.max_iterations = 50;
  options.max_energy_evaluations = 1000;
  options.function_tolerance = 1e-12;
  options.fixed_axes = ParseTangentAxes("tz");
  ToyEnergy energy(truth_, centred);
  const Pose start_pose(
      SO3Exp(Eigen::Vector3d(0.0, 0.06, 0.05)) * truth_.rotation(),
      truth_.translation_mm() + Eigen::Vector3d(5.0, -4.0, 12.0));
  const ScoredPose start = Scored(energy, start_pose);
  const CeresRefinementResult result =
      CeresRefinement(options).Refine(observation_, energy, start);
  ASSERT_TRUE(result.improved);
  EXPECT_EQ(result.pose.pose.translation_mm().z(),
            start_pose.translation_mm().z());
  EXPECT_LT(
      RotationAngleBetween(result.pose.pose.rotation(), truth_.rotation()) *
          180.0 / kPi,
      0.05)
      << result.solver_report;
  EXPECT_LT((result.pose.pose.translation_mm() - truth_.translation_mm())
                .head<2>()
                .norm(),
            0.1)
      << result.solver_report;
  // Every gradient: x and the 10 stencil poses of the five free axes.
  for (int size : energy.batch_sizes) EXPECT_TRUE(size == 1 || size == 11);
  EXPECT_NE(std::find(energy.batch_sizes.begin(), energy.batch_sizes.end(), 11),
            energy.batch_sizes.end());
}

TEST(CeresRefinementOptionsTest, ParsesTheTangentAxesByName) {
  const TangentAxisMask none = ParseTangentAxes("");
  EXPECT_EQ(std::count(none.begin(), none.end(), true), 0);
  const TangentAxisMask some = ParseTangentAxes("tz,rx");
  const TangentAxisMask expected = {true, false, false, false, false, true};
  EXPECT_EQ(some, expected);
  try {
    ParseTangentAxes("rx,depth");
    FAIL() << "an unknown axis was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("'depth'"), std::string::npos)
        << error.what();
  }
}

TEST_F(CeresRefinementTest, RespectsEvaluationAndIterationBounds) {
  for (const int budget : {13, 40, 100}) {
    ToyEnergy energy(truth_, points_);
    const ScoredPose start =
        Scored(energy, Perturbed(truth_, 20.0, 30.0, rng_));
    energy.ResetCost();
    CeresRefinementOptions options;
    options.max_iterations = 100;
    options.max_energy_evaluations = budget;
    options.function_tolerance = 0.0;
    const CeresRefinementResult result =
        CeresRefinement(options).Refine(observation_, energy, start);
    EXPECT_LE(result.energy_evaluations, budget);
    EXPECT_GE(result.energy_evaluations, 13);
    EXPECT_EQ(result.energy_evaluations, energy.cost().evaluations);
  }
  ToyEnergy energy(truth_, points_);
  const ScoredPose start = Scored(energy, Perturbed(truth_, 20.0, 30.0, rng_));
  CeresRefinementOptions options;
  options.max_iterations = 2;
  options.max_energy_evaluations = 10000;
  options.function_tolerance = 0.0;
  const CeresRefinementResult result =
      CeresRefinement(options).Refine(observation_, energy, start);
  EXPECT_GE(result.iterations, 1);
  EXPECT_LE(result.iterations, 2);
}

TEST_F(CeresRefinementTest, KeepsTheStartUnlessStrictlyLower) {
  const Pose start_pose = Perturbed(truth_, 10.0, 20.0, rng_);
  SpikedEnergy energy(truth_, points_, start_pose);
  const ScoredPose start = Scored(energy, start_pose);
  ASSERT_EQ(start.energy, -1.0);
  const CeresRefinementResult result = CeresRefinement(CeresRefinementOptions())
                                           .Refine(observation_, energy, start);
  EXPECT_FALSE(result.improved);
  EXPECT_EQ(result.pose.energy, -1.0);
  EXPECT_LT((result.pose.pose.rotation() - start_pose.rotation()).norm(),
            1e-15);
  EXPECT_GT(result.energy_evaluations, 13);  // it did descend, but not below
}

TEST(CeresRefinementOptionsTest, RejectsBadOptions) {
  CeresRefinementOptions options;
  options.max_energy_evaluations = 12;
  EXPECT_THROW(CeresRefinement{options}, Error);
  options = CeresRefinementOptions();
  options.stencil_step_px = 0.0;
  EXPECT_THROW(CeresRefinement{options}, Error);
  options = CeresRefinementOptions();
  options.max_iterations = 0;
  EXPECT_THROW(CeresRefinement{options}, Error);
  // With tz fixed a gradient costs 11 poses; with every axis fixed there is
  // nothing to refine.
  options = CeresRefinementOptions();
  options.fixed_axes = ParseTangentAxes("tz");
  options.max_energy_evaluations = 11;
  EXPECT_NO_THROW(CeresRefinement{options});
  options.max_energy_evaluations = 10;
  EXPECT_THROW(CeresRefinement{options}, Error);
  options = CeresRefinementOptions();
  options.fixed_axes = ParseTangentAxes("rx,ry,rz,tx,ty,tz");
  EXPECT_THROW(CeresRefinement{options}, Error);
}

}  // namespace
}  // namespace posesynth

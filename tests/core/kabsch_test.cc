#include "posesynth/core/kabsch.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "posesynth/core/pose.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

std::vector<Eigen::Vector3d> Transform(
    const Pose& pose, const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> result;
  for (const auto& p : points) result.push_back(pose * p);
  return result;
}

TEST(KabschTest, RecoversPoseFromThreeExactPoints) {
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Pose truth(
        RandomRotation(rng),
        Eigen::Vector3d(rng.Uniform(-100, 100), rng.Uniform(-100, 100),
                        rng.Uniform(500, 1000)));
    std::vector<Eigen::Vector3d> object;
    for (int k = 0; k < 3; ++k) {
      object.emplace_back(rng.Uniform(-50, 50), rng.Uniform(-50, 50),
                          rng.Uniform(-50, 50));
    }
    const auto estimate = Kabsch(object, Transform(truth, object));
    ASSERT_TRUE(estimate.has_value());
    EXPECT_LT((estimate->rotation() - truth.rotation()).norm(), 1e-9);
    EXPECT_LT((estimate->translation_mm() - truth.translation_mm()).norm(),
              1e-9);
  }
}

TEST(KabschTest, NoisyPointsGiveTheLeastSquaresSolution) {
  Rng rng(2);
  const Pose truth(RandomRotation(rng), Eigen::Vector3d(10, 20, 800));
  std::vector<Eigen::Vector3d> object, camera;
  for (int k = 0; k < 200; ++k) {
    object.emplace_back(rng.Uniform(-80, 80), rng.Uniform(-80, 80),
                        rng.Uniform(-80, 80));
    camera.push_back(truth * object.back() +
                     Eigen::Vector3d(rng.Gaussian(0, 2), rng.Gaussian(0, 2),
                                     rng.Gaussian(0, 2)));
  }
  const auto estimate = Kabsch(object, camera);
  ASSERT_TRUE(estimate.has_value());
  auto cost = [&](const Pose& pose) {
    double sum = 0.0;
    for (size_t k = 0; k < object.size(); ++k) {
      sum += (pose * object[k] - camera[k]).squaredNorm();
    }
    return sum;
  };
  // Close to the truth, and no small perturbation of it does better.
  EXPECT_LT(RotationAngleBetween(estimate->rotation(), truth.rotation()), 0.01);
  const double best = cost(*estimate);
  EXPECT_LE(best, cost(truth));
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d axis(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Pose perturbed(
        Eigen::AngleAxisd(1e-3, axis.normalized()).toRotationMatrix() *
            estimate->rotation(),
        estimate->translation_mm() + Eigen::Vector3d(rng.Gaussian(0, 0.1),
                                                     rng.Gaussian(0, 0.1),
                                                     rng.Gaussian(0, 0.1)));
    EXPECT_GE(cost(perturbed), best);
  }
}

TEST(KabschTest, ReflectedCorrespondencesStillGiveARotation) {
  std::vector<Eigen::Vector3d> object = {
      {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : object) mirrored.emplace_back(-p.x(), p.y(), p.z());
  const auto estimate = Kabsch(object, mirrored);
  ASSERT_TRUE(estimate.has_value());
  EXPECT_NEAR(estimate->rotation().determinant(), 1.0, 1e-9);
}

TEST(KabschTest, ReportsDegenerateInput) {
  const std::vector<Eigen::Vector3d> collinear = {
      {0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  EXPECT_FALSE(Kabsch(collinear, collinear).has_value());
  const std::vector<Eigen::Vector3d> coincident = {
      {5, 5, 5}, {5, 5, 5}, {5, 5, 5}};
  EXPECT_FALSE(Kabsch(coincident, coincident).has_value());
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(Kabsch(two, two).has_value());
  const std::vector<Eigen::Vector3d> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_FALSE(Kabsch(three, two).has_value());
  const std::vector<Eigen::Vector3d> with_nan = {
      {0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}};
  EXPECT_FALSE(Kabsch(with_nan, three).has_value());
}

}  // namespace
}  // namespace posesynth

#include "posesynth/eval/instance_matching.h"

#include <gtest/gtest.h>

#include <cmath>

namespace posesynth {
namespace {

// Four points; diameter 100 mm, so the threshold is 10 mm.
ObjectModel Tetrahedron() {
  ObjectModel model;
  model.obj_id = 4;
  model.mesh.vertices_mm = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
  model.info.diameter_mm = 100.0;
  return model;
}

const Camera kCamera(500, 500, 320, 240, 640, 480);

Pose At(double x, double y, double z) {
  return Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, z));
}

PoseEstimate Estimate(double score, const Pose& pose) {
  PoseEstimate estimate;
  estimate.score = score;
  estimate.pose = pose;
  return estimate;
}

TEST(InstanceMatchingTest, HighestScoreFirstToTheNearestInstance) {
  const PoseErrors errors(Tetrahedron());
  const std::vector<Pose> truths = {At(0, 0, 800), At(0, 100, 800)};
  // The best estimate is near the second instance.
  const std::vector<PoseEstimate> estimates = {Estimate(0.8, At(2, 0, 800)),
                                               Estimate(0.9, At(0, 101, 800))};
  int unmatched = -1;
  const auto result = MatchEstimatesToInstances(errors, kCamera, truths,
                                                estimates, 0.1, &unmatched);
  ASSERT_EQ(result.size(), 2u);
  EXPECT_EQ(unmatched, 0);
  EXPECT_TRUE(result[0].has_estimate);
  EXPECT_DOUBLE_EQ(result[0].score, 0.8);
  EXPECT_NEAR(result[0].add_mm, 2.0, 1e-12);
  EXPECT_TRUE(result[0].correct);
  EXPECT_DOUBLE_EQ(result[1].score, 0.9);
  EXPECT_NEAR(result[1].add_mm, 1.0, 1e-12);
  EXPECT_NEAR(result[1].translation_error_mm, 1.0, 1e-12);
  EXPECT_NEAR(result[1].rotation_error_deg, 0.0, 1e-6);
  EXPECT_NEAR(result[1].mspd_px, 500.0 / 800.0, 1e-12);
  EXPECT_TRUE(result[1].correct);
}

// BOP matches an estimate only below the threshold: a wrong high-score
// estimate nearest to instance A does not take A from a correct one.
TEST(InstanceMatchingTest, AWrongEstimateDoesNotTakeTheInstanceOfACorrectOne) {
  const PoseErrors errors(Tetrahedron());
  const std::vector<Pose> truths = {At(0, 0, 800), At(0, 100, 800)};
  const std::vector<PoseEstimate> estimates = {Estimate(0.9, At(30, 0, 800)),
                                               Estimate(0.5, At(0, 0, 800))};
  const auto result =
      MatchEstimatesToInstances(errors, kCamera, truths, estimates, 0.1);
  EXPECT_TRUE(result[0].correct);
  EXPECT_DOUBLE_EQ(result[0].score, 0.5);
  EXPECT_DOUBLE_EQ(result[0].add_mm, 0.0);
  // The wrong estimate is reported on the instance left over.
  EXPECT_TRUE(result[1].has_estimate);
  EXPECT_FALSE(result[1].correct);
  EXPECT_DOUBLE_EQ(result[1].score, 0.9);
  EXPECT_NEAR(result[1].add_mm, std::hypot(30.0, 100.0), 1e-9);
}

TEST(InstanceMatchingTest, OnlyTheTopEstimatesCount) {
  const PoseErrors errors(Tetrahedron());
  const std::vector<Pose> truths = {At(0, 0, 800)};
  // The exact estimate has the lowest score: only the best-scored one counts.
  const std::vector<PoseEstimate> estimates = {Estimate(0.2, At(0, 0, 800)),
                                               Estimate(0.7, At(0, 20, 800)),
                                               Estimate(0.6, At(0, 1, 800))};
  int unmatched = -1;
  const auto result = MatchEstimatesToInstances(errors, kCamera, truths,
                                                estimates, 0.1, &unmatched);
  EXPECT_EQ(unmatched, 2);
  EXPECT_DOUBLE_EQ(result[0].score, 0.7);
  EXPECT_NEAR(result[0].add_mm, 20.0, 1e-12);
  EXPECT_FALSE(result[0].correct);
}

TEST(InstanceMatchingTest, EqualScoresKeepTheInputOrder) {
  const PoseErrors errors(Tetrahedron());
  const auto result = MatchEstimatesToInstances(
      errors, kCamera, {At(0, 0, 800)},
      {Estimate(0.5, At(0, 3, 800)), Estimate(0.5, At(0, 1, 800))}, 0.1);
  EXPECT_NEAR(result[0].add_mm, 3.0, 1e-12);
}

TEST(InstanceMatchingTest, InstancesWithoutEstimatesAreWrongWithNaNErrors) {
  const PoseErrors errors(Tetrahedron());
  const auto result = MatchEstimatesToInstances(
      errors, kCamera, {At(0, 0, 800), At(0, 100, 800)},
      {Estimate(1.0, At(0, 100, 800))}, 0.1);
  ASSERT_EQ(result.size(), 2u);
  EXPECT_FALSE(result[0].has_estimate);
  EXPECT_FALSE(result[0].correct);
  for (double value :
       {result[0].score, result[0].add_mm, result[0].adds_mm, result[0].mssd_mm,
        result[0].mspd_px, result[0].rotation_error_deg,
        result[0].translation_error_mm}) {
    EXPECT_TRUE(std::isnan(value));
  }
  EXPECT_TRUE(result[1].correct);
}

}  // namespace
}  // namespace posesynth

// ConsensusEnergy: the share of the forest's evidence a pose leaves
// unexplained, weighted by the object probability and averaged over the
// trees, with a truncated quadratic per correspondence; read on a stride
// grid, without pixels of no probability or no depth; refused for bad
// settings and for an observation that lacks an image or mixes sizes.
#include "posesynth/energy/consensus_energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "posesynth/core/error.h"
#include "synthetic_frame_testing.h"

namespace posesynth {
namespace {

constexpr int kSize = 8;
constexpr float kDepthMm = 500.0f;
const float kNan = std::numeric_limits<float>::quiet_NaN();

// An 8x8 frame of depth 500 mm whose every pixel predicts, in each of two
// trees, its own camera point: the identity pose explains all of it.
struct TinyFrame {
  Camera camera{100.0, 100.0, 3.5, 3.5, kSize, kSize};
  cv::Mat depth_mm{kSize, kSize, CV_32FC1, cv::Scalar(kDepthMm)};
  ObjectPrediction prediction;

  TinyFrame() {
    prediction.probability = cv::Mat(kSize, kSize, CV_32FC1, cv::Scalar(1.0));
    const cv::Mat points = camera.BackProjectDepth(depth_mm);
    prediction.tree_coordinates_mm = {points.clone(), points.clone()};
  }
  Observation observation() const {
    Observation o;
    o.camera = &camera;
    o.depth_mm = &depth_mm;
    o.prediction = &prediction;
    return o;
  }
};

Pose Moved(double x_mm) {
  return Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x_mm, 0.0, 0.0));
}

ConsensusEnergyConfig Config(double inlier_mm, int stride_px) {
  ConsensusEnergyConfig config;
  config.inlier_mm = inlier_mm;
  config.stride_px = stride_px;
  return config;
}

TEST(ConsensusEnergyTest, IsTheTruncatedQuadraticOfTheResidualOverTau) {
  const TinyFrame frame;
  ConsensusEnergy energy(Config(20.0, 1));
  EXPECT_NEAR(energy.Evaluate(frame.observation(), Moved(0.0)), 0.0, 1e-9);
  // Every correspondence is off by 10 mm: (10 / 20)^2.
  EXPECT_NEAR(energy.Evaluate(frame.observation(), Moved(10.0)), 0.25, 1e-9);
  EXPECT_NEAR(energy.Evaluate(frame.observation(), Moved(-16.0)), 0.64, 1e-9);
  EXPECT_DOUBLE_EQ(energy.Evaluate(frame.observation(), Moved(25.0)), 1.0);
}

TEST(ConsensusEnergyTest, WeighsPixelsByProbabilityAndAveragesTheTrees) {
  TinyFrame frame;
  // The left half: probability 0.5, no coordinate in tree 1.
  for (int row = 0; row < kSize; ++row) {
    for (int col = 0; col < kSize / 2; ++col) {
      frame.prediction.probability.at<float>(row, col) = 0.5f;
      frame.prediction.tree_coordinates_mm[1].at<cv::Vec3f>(row, col) =
          cv::Vec3f(kNan, kNan, kNan);
    }
  }
  ConsensusEnergy energy(Config(20.0, 1));
  // Left: weight 0.5 x 32 pixels, each half explained (tree 1 costs 1);
  // right: weight 1 x 32 pixels, explained. (0.5 * 32 * 0.5) / (16 + 32).
  EXPECT_NEAR(energy.Evaluate(frame.observation(), Moved(0.0)), 8.0 / 48.0,
              1e-9);
}

TEST(ConsensusEnergyTest, ReadsTheStrideGridAndSkipsPixelsWithoutEvidence) {
  TinyFrame frame;
  for (int row = 0; row < kSize; ++row) {
    for (int col = 0; col < kSize; ++col) {
      const bool on_grid = row % 2 == 0 && col % 2 == 0;
      // Off the grid, and on it without probability or depth: wrong
      // coordinates that would cost 1 if they were read.
      const bool unread = !on_grid || (row == 0 && col <= 2);
      if (!unread) continue;
      for (cv::Mat& coordinates : frame.prediction.tree_coordinates_mm) {
        coordinates.at<cv::Vec3f>(row, col) = cv::Vec3f(1e4f, 0.0f, 0.0f);
      }
    }
  }
  frame.prediction.probability.at<float>(0, 0) = 0.0f;
  frame.depth_mm.at<float>(0, 2) = 0.0f;
  ConsensusEnergy energy(Config(20.0, 2));
  EXPECT_NEAR(energy.Evaluate(frame.observation(), Moved(0.0)), 0.0, 1e-9);
  EXPECT_GT(ConsensusEnergy(Config(20.0, 1))
                .Evaluate(frame.observation(), Moved(0.0)),
            0.5);
}

TEST(ConsensusEnergyTest, IsZeroWithoutEvidence) {
  TinyFrame frame;
  frame.prediction.probability.setTo(0.0);
  ConsensusEnergy energy(Config(20.0, 1));
  EXPECT_EQ(energy.Evaluate(frame.observation(), Moved(50.0)), 0.0);
}

TEST(ConsensusEnergyTest, BatchEqualsPoseByPoseAndRendersNothing) {
  const TinyFrame frame;
  ConsensusEnergy energy(Config(20.0, 1));
  const std::vector<Pose> poses = {Moved(0.0), Moved(5.0), Moved(30.0)};
  const std::vector<double> batch =
      energy.EvaluateBatch(frame.observation(), poses);
  ASSERT_EQ(batch.size(), poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(batch[k], energy.Evaluate(frame.observation(), poses[k]));
  }
  EXPECT_EQ(energy.cost().evaluations, 6);
  EXPECT_EQ(energy.cost().renders, 0);
}

TEST(ConsensusEnergyTest, IsLowestAtTheTruthOfAGeneratedFrame) {
  testing::SyntheticFrameOptions options;
  options.outlier_fraction = 0.2;
  const testing::SyntheticFrame frame = testing::MakeSyntheticFrame(options);
  ConsensusEnergy energy(ConsensusEnergyConfig{});
  const double at_truth = energy.Evaluate(frame.observation(), frame.truth);
  // About the outliers' share; depth noise of 1.5 mm costs ~0.6% more.
  EXPECT_NEAR(at_truth, 0.2, 0.05);
  Rng rng(3);
  for (int k = 0; k < 10; ++k) {
    const Pose moved = testing::PerturbedPose(frame.truth, 5.0, 10.0, &rng);
    EXPECT_GT(energy.Evaluate(frame.observation(), moved), at_truth + 0.05);
  }
}

TEST(ConsensusEnergyTest, RefusesBadSettingsAndIncompleteObservations) {
  EXPECT_THROW(ConsensusEnergy(Config(0.0, 1)), Error);
  EXPECT_THROW(ConsensusEnergy(Config(std::nan(""), 1)), Error);
  EXPECT_THROW(ConsensusEnergy(Config(20.0, 0)), Error);

  ConsensusEnergy energy(Config(20.0, 1));
  TinyFrame frame;
  Observation no_depth = frame.observation();
  no_depth.depth_mm = nullptr;
  EXPECT_THROW(energy.Evaluate(no_depth, Moved(0.0)), Error);
  Observation no_prediction = frame.observation();
  no_prediction.prediction = nullptr;
  EXPECT_THROW(energy.Evaluate(no_prediction, Moved(0.0)), Error);

  frame.depth_mm = cv::Mat(kSize, kSize + 1, CV_32FC1, cv::Scalar(kDepthMm));
  try {
    energy.Evaluate(frame.observation(), Moved(0.0));
    ADD_FAILURE() << "a 9x8 depth was accepted for an 8x8 camera";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("depth (9x8)"), std::string::npos)
        << error.what();
  }
  TinyFrame small_tree;
  small_tree.prediction.tree_coordinates_mm[1] =
      cv::Mat(2, 2, CV_32FC3, cv::Scalar::all(0));
  EXPECT_THROW(energy.Evaluate(small_tree.observation(), Moved(0.0)), Error);
}

}  // namespace
}  // namespace posesynth

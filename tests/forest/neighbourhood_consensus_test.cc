// NeighbourhoodConsensus on hand-made predictions, whose consensus can be
// worked out by hand, and inside Forest::Predict.
#include "posesynth/forest/neighbourhood_consensus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "posesynth/core/error.h"
#include "posesynth/forest/forest.h"
#include "synthetic_scene_testing.h"

namespace posesynth {
namespace {

constexpr int kWidth = 24;
constexpr int kHeight = 16;
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

NeighbourhoodConsensus Consensus(int radius_px) {
  NeighbourhoodConsensus consensus;
  consensus.radius_px = radius_px;
  consensus.inlier_mm = 20.0f;
  consensus.min_probability = 0.1f;
  return consensus;
}

// One object seen by `trees` trees at every pixel (all with depth), each
// tree's coordinate coordinates_mm(x, y), probability 0.9 everywhere.
template <typename Coordinates>
ForestPrediction Prediction(int trees, Coordinates coordinates_mm) {
  ObjectPrediction object;
  object.obj_id = 1;
  object.probability = cv::Mat(kHeight, kWidth, CV_32FC1, cv::Scalar(0.9f));
  for (int t = 0; t < trees; ++t) {
    object.tree_probability.push_back(object.probability.clone());
    cv::Mat c(kHeight, kWidth, CV_32FC3);
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        c.at<cv::Vec3f>(y, x) = coordinates_mm(t, x, y);
      }
    }
    object.tree_coordinates_mm.push_back(c);
  }
  ForestPrediction prediction;
  prediction.objects.push_back(object);
  return prediction;
}

// A depth image with depth (800 mm) at every pixel.
cv::Mat AllDepth() {
  return cv::Mat(kHeight, kWidth, CV_32FC1, cv::Scalar(800.0f));
}

cv::Vec3f At(const ForestPrediction& p, int tree, int x, int y) {
  return p.objects[0].tree_coordinates_mm[tree].at<cv::Vec3f>(y, x);
}

TEST(NeighbourhoodConsensusTest, OffLeavesThePredictionAsItIs) {
  ForestPrediction prediction = Prediction(3, [](int t, int x, int y) {
    return cv::Vec3f(10.0f * x + t, 7.0f * y, (x * y) % 5 == 0 ? kNan : 1.0f);
  });
  const ForestPrediction before = prediction;
  ApplyNeighbourhoodConsensus(Consensus(0), AllDepth(), 1, &prediction);
  EXPECT_TRUE(testing::SamePrediction(before, prediction));
}

TEST(NeighbourhoodConsensusTest, OutvotesOutliersOfAMinority) {
  // A flat patch at (100, 50, 0) mm with outliers at (-200, 50, 0), 300 mm
  // away: one pixel, (5, 8), and a stripe of two columns, 11 and 12. The
  // window's median is the patch wherever the outliers are fewer than half
  // (at (10, 8) the stripe gives 2 of 5 columns; a mean would land between
  // patch and stripe, 120 mm from the patch), and the mean of the samples
  // near it is the patch exactly.
  ForestPrediction prediction = Prediction(3, [](int, int x, int y) {
    const bool outlier = (x == 5 && y == 8) || x == 11 || x == 12;
    return outlier ? cv::Vec3f(-200, 50, 0) : cv::Vec3f(100, 50, 0);
  });
  ApplyNeighbourhoodConsensus(Consensus(2), AllDepth(), 2, &prediction);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(At(prediction, t, 5, 8), cv::Vec3f(100, 50, 0));
    EXPECT_EQ(At(prediction, t, 6, 8), cv::Vec3f(100, 50, 0));
    EXPECT_EQ(At(prediction, t, 10, 8), cv::Vec3f(100, 50, 0));
  }
  // So are the stripe's own pixels: their windows hold 2 stripe columns of 5.
  EXPECT_EQ(At(prediction, 0, 11, 8), cv::Vec3f(100, 50, 0));
  EXPECT_EQ(At(prediction, 0, 12, 8), cv::Vec3f(100, 50, 0));
}

TEST(NeighbourhoodConsensusTest, BlendsLeafMosaicsIntoTheRamp) {
  // The truth: x_mm = 4 x, a ramp of 4 mm per pixel. Each tree holds one
  // mode per leaf: tree t is constant over blocks of 4 pixels shifted by t,
  // at the ramp's value at the block's centre. Away from the image's border
  // a window of radius 2 spans 5 columns around x, all within 20 mm of the
  // median, so the consensus is the mean of the trees' block values over 5
  // columns: a tree's value is 4 x + e with e in {6, 2, -2, -6} mm over
  // a block (mean 0), so the mean over 5 columns is 4 x within 1.2 mm, and
  // neighbours differ by the ramp's 4 mm and at most 2.4 mm more, where
  // every tree jumps by 16 mm at its blocks' edges.
  const auto ramp = [](int t, int x, int) {
    const int block = (x + t) / 4;
    return cv::Vec3f(4.0f * (4 * block + 1.5f - t), 0.0f, 0.0f);
  };
  ForestPrediction prediction = Prediction(3, ramp);
  double raw_error_mm = 0.0, consensus_error_mm = 0.0;
  ApplyNeighbourhoodConsensus(Consensus(2), AllDepth(), 2, &prediction);
  for (int x = 2; x < kWidth - 2; ++x) {
    const float truth_mm = 4.0f * x;
    raw_error_mm += std::abs(ramp(0, x, 0)[0] - truth_mm);
    const float smooth_mm = At(prediction, 0, x, 8)[0];
    consensus_error_mm += std::abs(smooth_mm - truth_mm);
    EXPECT_NEAR(smooth_mm, truth_mm, 1.2f + 1e-3f) << "x " << x;
    if (x > 2) {
      EXPECT_LE(std::abs(smooth_mm - At(prediction, 0, x - 1, 8)[0]), 6.5f)
          << "x " << x;
    }
  }
  EXPECT_LT(consensus_error_mm, 0.5 * raw_error_mm);
}

TEST(NeighbourhoodConsensusTest, UnlikelyPixelsAndMissingModesDoNotVote) {
  // Column 11 is likely the object (p = 0.9) and says (50, 0, 0); the other
  // pixels are not (p = 0.05) and say (0, 0, 0), the window's majority.
  // Tree 1 holds no mode at (11, 8).
  ForestPrediction prediction = Prediction(3, [](int t, int x, int y) {
    if (t == 1 && x == 11 && y == 8) return cv::Vec3f(kNan, kNan, kNan);
    return x == 11 ? cv::Vec3f(50, 0, 0) : cv::Vec3f(0, 0, 0);
  });
  ObjectPrediction& object = prediction.objects[0];
  object.probability.setTo(0.05f);
  object.probability.col(11).setTo(0.9f);
  NeighbourhoodConsensus consensus = Consensus(2);
  consensus.smooth_probability = false;
  ApplyNeighbourhoodConsensus(consensus, AllDepth(), 1, &prediction);
  // Only the likely column votes; tree 1 keeps its NaN.
  EXPECT_EQ(At(prediction, 0, 11, 8), cv::Vec3f(50, 0, 0));
  EXPECT_TRUE(std::isnan(At(prediction, 1, 11, 8)[0]));
  EXPECT_EQ(At(prediction, 2, 11, 8), cv::Vec3f(50, 0, 0));
  // The unlikely pixels keep their own, beside the column and far from it.
  EXPECT_EQ(At(prediction, 0, 12, 8), cv::Vec3f(0, 0, 0));
  EXPECT_EQ(At(prediction, 0, 20, 8), cv::Vec3f(0, 0, 0));
  // The probabilities stay as they were.
  EXPECT_EQ(object.probability.at<float>(8, 13), 0.05f);
}

TEST(NeighbourhoodConsensusTest, ProbabilityIsTheMeanOverPixelsWithDepth) {
  ForestPrediction prediction =
      Prediction(2, [](int, int, int) { return cv::Vec3f(0, 0, 0); });
  ObjectPrediction& object = prediction.objects[0];
  object.probability.setTo(0.0f);
  object.probability.at<float>(8, 10) = 0.9f;
  object.tree_probability[1].setTo(0.0f);
  object.tree_probability[1].at<float>(8, 10) = 0.9f;
  // Column 12 has no depth (probability 0 there, as Forest::Predict
  // leaves it).
  cv::Mat depth_mm = AllDepth();
  depth_mm.col(12).setTo(0.0f);
  object.probability.col(12).setTo(0.0f);
  ApplyNeighbourhoodConsensus(Consensus(1), depth_mm, 1, &prediction);
  // The 3x3 window of (10, 8) holds 9 pixels with depth, one at 0.9.
  EXPECT_FLOAT_EQ(object.probability.at<float>(8, 10), 0.1f);
  EXPECT_FLOAT_EQ(object.tree_probability[1].at<float>(8, 10), 0.1f);
  // That of (11, 8) holds 6 with depth (column 12 has none).
  EXPECT_FLOAT_EQ(object.probability.at<float>(8, 11), 0.15f);
  // Without depth: still 0; far away: 0; tree 0 (0.9 everywhere): 0.9.
  EXPECT_EQ(object.probability.at<float>(8, 12), 0.0f);
  EXPECT_EQ(object.probability.at<float>(2, 2), 0.0f);
  EXPECT_FLOAT_EQ(object.tree_probability[0].at<float>(8, 11), 0.9f);
}

TEST(NeighbourhoodConsensusTest, RefusesInvalidSettingsAndImages) {
  ForestPrediction prediction =
      Prediction(1, [](int, int, int) { return cv::Vec3f(0, 0, 0); });
  NeighbourhoodConsensus consensus = Consensus(2);
  consensus.inlier_mm = 0.0f;
  EXPECT_THROW(consensus.Validate(), Error);
  consensus = Consensus(-1);
  EXPECT_THROW(consensus.Validate(), Error);
  consensus = Consensus(2);
  consensus.min_probability = 1.0f;
  EXPECT_THROW(consensus.Validate(), Error);
  consensus.min_probability = kNan;
  EXPECT_THROW(consensus.Validate(), Error);
  EXPECT_THROW(
      ApplyNeighbourhoodConsensus(
          Consensus(2), cv::Mat(kHeight + 1, kWidth, CV_32FC1), 1, &prediction),
      Error);
  Forest forest;
  EXPECT_THROW(forest.set_neighbourhood_consensus(consensus), Error);
}

TEST(NeighbourhoodConsensusTest, ForestPredictAppliesIt) {
  Rng rng(2015);
  std::vector<testing::SyntheticScene> train;
  for (int i = 0; i < 6; ++i) {
    train.push_back(testing::MakeSyntheticScene(64, 48, &rng));
  }
  const testing::SyntheticScene scene =
      testing::MakeSyntheticScene(64, 48, &rng);
  Forest forest = Forest::Train(testing::MakeSyntheticTrainingSet(train, &rng),
                                testing::SmallForestParameters(), 42, 2, false);
  ForestPrediction expected = forest.Predict(scene.bgr, scene.depth_mm);
  ApplyNeighbourhoodConsensus(Consensus(2), scene.depth_mm, 1, &expected);
  forest.set_neighbourhood_consensus(Consensus(2));
  const ForestPrediction filtered = forest.Predict(scene.bgr, scene.depth_mm);
  EXPECT_TRUE(testing::SamePrediction(expected, filtered));
  forest.set_neighbourhood_consensus(Consensus(0));
  EXPECT_FALSE(testing::SamePrediction(
      expected, forest.Predict(scene.bgr, scene.depth_mm)));
}

}  // namespace
}  // namespace posesynth

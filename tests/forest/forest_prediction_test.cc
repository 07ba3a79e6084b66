#include "posesynth/forest/forest_prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// Two trees over a 3x1 image; tree t's coordinate at pixel x is
// (100 t + x, 0, 0) unless set to NaN.
ObjectPrediction TwoTrees() {
  ObjectPrediction prediction;
  prediction.obj_id = 6;
  prediction.probability = cv::Mat(1, 3, CV_32FC1, cv::Scalar(0.5f));
  for (int t = 0; t < 2; ++t) {
    prediction.tree_probability.push_back(
        cv::Mat(1, 3, CV_32FC1, cv::Scalar(0.0f)));
    cv::Mat coordinates(1, 3, CV_32FC3);
    for (int x = 0; x < 3; ++x) {
      coordinates.at<cv::Vec3f>(0, x) = cv::Vec3f(100.0f * t + x, 0.0f, 0.0f);
    }
    prediction.tree_coordinates_mm.push_back(coordinates);
  }
  return prediction;
}

TEST(CombinedCoordinateTest, TakesTheMostLikelyTreeThatHoldsAMode) {
  ObjectPrediction prediction = TwoTrees();
  // Pixel 0: tree 1 more likely, and it holds a mode.
  prediction.tree_probability[0].at<float>(0, 0) = 0.2f;
  prediction.tree_probability[1].at<float>(0, 0) = 0.7f;
  // Pixel 1: tree 1 more likely, but without a mode: tree 0 answers.
  prediction.tree_probability[0].at<float>(0, 1) = 0.2f;
  prediction.tree_probability[1].at<float>(0, 1) = 0.7f;
  prediction.tree_coordinates_mm[1].at<cv::Vec3f>(0, 1) =
      cv::Vec3f(kNan, kNan, kNan);
  // Pixel 2: no tree holds a mode.
  for (int t = 0; t < 2; ++t) {
    prediction.tree_coordinates_mm[t].at<cv::Vec3f>(0, 2) =
        cv::Vec3f(kNan, kNan, kNan);
  }

  EXPECT_EQ(prediction.CombinedCoordinateMm(0, 0), cv::Vec3f(100, 0, 0));
  EXPECT_EQ(prediction.CombinedCoordinateMm(1, 0), cv::Vec3f(1, 0, 0));
  EXPECT_TRUE(std::isnan(prediction.CombinedCoordinateMm(2, 0)[0]));

  const cv::Mat combined = prediction.CombinedCoordinatesMm();
  ASSERT_EQ(combined.type(), CV_32FC3);
  ASSERT_EQ(combined.size(), cv::Size(3, 1));
  EXPECT_EQ(combined.at<cv::Vec3f>(0, 0), cv::Vec3f(100, 0, 0));
  EXPECT_EQ(combined.at<cv::Vec3f>(0, 1), cv::Vec3f(1, 0, 0));
  EXPECT_TRUE(std::isnan(combined.at<cv::Vec3f>(0, 2)[1]));
}

TEST(CombinedCoordinateTest, WithoutPerTreeProbabilitiesTakesTheFirstMode) {
  ObjectPrediction prediction = TwoTrees();
  prediction.tree_probability.clear();
  prediction.tree_coordinates_mm[0].at<cv::Vec3f>(0, 1) =
      cv::Vec3f(kNan, 0.0f, 0.0f);
  EXPECT_EQ(prediction.CombinedCoordinateMm(0, 0), cv::Vec3f(0, 0, 0));
  EXPECT_EQ(prediction.CombinedCoordinateMm(1, 0), cv::Vec3f(101, 0, 0));
}

TEST(CombinedCoordinateTest, NoTreesGiveAnEmptyImage) {
  ObjectPrediction prediction;
  EXPECT_TRUE(prediction.CombinedCoordinatesMm().empty());
}

TEST(ForestPredictionTest, ImageBytesCountsEveryImageOfEveryObject) {
  // Per pixel and object: 4 (probability) + 2 trees x (4 + 12).
  ForestPrediction prediction;
  prediction.objects = {TwoTrees(), TwoTrees()};
  EXPECT_EQ(prediction.ImageBytes(), 2u * 3u * (4u + 2u * 16u));
  EXPECT_EQ(ForestPrediction().ImageBytes(), 0u);
}

TEST(ForestPredictionTest, NamesAnObjectItDoesNotKnow) {
  ForestPrediction prediction;
  prediction.objects.push_back(TwoTrees());
  EXPECT_EQ(&prediction.ForObject(6), &prediction.objects[0]);
  try {
    prediction.ForObject(7);
    FAIL() << "no error for an unknown object";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("object 7"), std::string::npos);
  }
}

}  // namespace
}  // namespace posesynth

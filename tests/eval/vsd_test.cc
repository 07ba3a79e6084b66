// VsdErrors in closed form: the truth scores 0; an estimate hidden behind a
// wall of real depth is not visible and scores 1; a shift beyond delta
// everywhere scores 1; missing test depth counts as visible (the toolkit's
// bop19 rule); a half overlap scores the uncovered share of the union.

#include "posesynth/eval/vsd.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

const std::vector<double> kTaus = {0.05, 0.1, 0.2, 0.5};
const Camera kCamera(500, 500, 20, 15, 40, 30);
constexpr double kDiameter = 100.0;

// A depth image, value inside the rectangle [x0, x1) x [y0, y1), 0 outside.
cv::Mat Square(int x0, int x1, int y0, int y1, float value_mm) {
  cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(0));
  depth(cv::Rect(x0, y0, x1 - x0, y1 - y0)).setTo(value_mm);
  return depth;
}

std::vector<double> Vsd(const cv::Mat& est, const cv::Mat& gt,
                        const cv::Mat& test) {
  return VsdErrors(est, gt, test, kCamera, kDiameter, 15.0, kTaus);
}

TEST(VsdTest, TheTruthScoresZero) {
  const cv::Mat gt = Square(10, 30, 5, 25, 800);
  cv::Mat test(30, 40, CV_32FC1, cv::Scalar(1200));  // a table behind
  gt.copyTo(test, gt > 0);
  for (double e : Vsd(gt, gt, test)) EXPECT_EQ(e, 0.0);
}

TEST(VsdTest, AnEstimateBehindAWallIsInvisible) {
  // The object is seen at 800 mm on the left; on the right a wall stands at
  // 500 mm, in front of the estimate at 900: only V_gt remains.
  const cv::Mat gt = Square(2, 12, 5, 25, 800);
  const cv::Mat est = Square(25, 35, 5, 25, 900);
  cv::Mat test(30, 40, CV_32FC1, cv::Scalar(500));
  gt.copyTo(test, gt > 0);
  for (double e : Vsd(est, gt, test)) EXPECT_EQ(e, 1.0);
}

TEST(VsdTest, AShiftBeyondDeltaEverywhereScoresOne) {
  const cv::Mat gt = Square(10, 30, 5, 25, 800);
  const cv::Mat est = Square(10, 30, 5, 25, 860);  // 60 mm > delta behind
  cv::Mat test = gt.clone();
  // V_est takes V_gt's pixels where the estimate has a surface, so all the
  // union is the intersection, each pixel off by >= 0.6 d > every tau.
  for (double e : Vsd(est, gt, test)) EXPECT_EQ(e, 1.0);
}

TEST(VsdTest, MissingTestDepthCountsAsVisible) {
  const cv::Mat gt = Square(18, 22, 13, 17, 800);  // near the image centre
  const cv::Mat est = Square(18, 22, 13, 17, 807);
  const cv::Mat no_depth(30, 40, CV_32FC1, cv::Scalar(0));
  // |D_gt - D_est| / d is 0.07 (times sqrt(1 + r^2) < 1.0001 here).
  const std::vector<double> errors = Vsd(est, gt, no_depth);
  EXPECT_EQ(errors[0], 1.0);  // tau 0.05
  EXPECT_EQ(errors[1], 0.0);  // tau 0.1
  EXPECT_EQ(errors[3], 0.0);
}

TEST(VsdTest, HalfOverlapScoresTheUncoveredShare) {
  const cv::Mat gt = Square(0, 10, 0, 10, 800);
  const cv::Mat est = Square(5, 15, 0, 10, 800);
  // Test depth only on the object: the estimate's right half sees none and
  // counts as visible; union 150 px, intersection 50 at distance 0.
  const std::vector<double> errors = Vsd(est, gt, gt);
  for (double e : errors) EXPECT_NEAR(e, 100.0 / 150.0, 1e-12);
}

TEST(VsdTest, EmptyUnionScoresOneAndBadInputsAreRefused) {
  const cv::Mat none(30, 40, CV_32FC1, cv::Scalar(0));
  for (double e : Vsd(none, none, none)) EXPECT_EQ(e, 1.0);
  EXPECT_THROW(Vsd(cv::Mat(30, 41, CV_32FC1, cv::Scalar(0)), none, none),
               Error);
  EXPECT_THROW(VsdErrors(none, none, none, kCamera, 0.0, 15.0, kTaus), Error);
}

}  // namespace
}  // namespace posesynth

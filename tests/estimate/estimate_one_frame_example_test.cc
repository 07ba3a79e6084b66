// End-to-end: the example examples/estimate_one_frame.cc on the tiny dataset
// and forest of tiny_estimation_testing.h. It prints, for the object of the
// first test frame, a rigid pose in front of the camera and that pose's ADD
// error to the frame's ground truth; a missing forest is named.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/core/pose.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/io/bop_dataset.h"
#include "tiny_estimation_testing.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kExample =
    POSESYNTH_BINARY_DIR "/examples/estimate_one_frame";
constexpr int kObjId = testing::kTinyEstimationObjId;  // LM-O can

using testing::ReadText;

// The numbers that follow `label` in text.
std::vector<double> NumbersAfter(const std::string& text,
                                 const std::string& label, int count) {
  const size_t at = text.find(label);
  if (at == std::string::npos) return {};
  std::istringstream stream(text.substr(at + label.size()));
  std::vector<double> numbers(count);
  for (double& number : numbers) stream >> number;
  if (!stream) return {};
  return numbers;
}

TEST(EstimateOneFrameExampleTest, PrintsAPoseAndItsAddErrorToTheTruth) {
  // The tiny data are shared and only read; the log goes to dir.
  const std::string data = testing::TinyEstimationData();
  const std::string dir = testing::ProcessTestDir("estimate_one_frame_test");
  fs::create_directories(dir);
  const std::string root = data + "/dataset";
  ASSERT_EQ(testing::CountTestInstances(root, kObjId), 2);
  const std::string log = dir + "/log.txt";
  ASSERT_EQ(
      testing::RunProgram(kExample, root + " " + data + "/forest.bin", log), 0)
      << ReadText(log);
  const std::string printed = ReadText(log);
  EXPECT_NE(printed.find("scene 0 image 0, object 5\n"), std::string::npos)
      << printed;

  const std::vector<double> r = NumbersAfter(printed, "R =", 9);
  const std::vector<double> t = NumbersAfter(printed, "t =", 3);
  const std::vector<double> add = NumbersAfter(printed, "ground truth:", 1);
  ASSERT_EQ(r.size(), 9u) << printed;
  ASSERT_EQ(t.size(), 3u) << printed;
  ASSERT_EQ(add.size(), 1u) << printed;
  // A rotation (Pose refuses anything else) and a point in front of the
  // camera, whose ADD to the truth is the one printed.
  const Pose pose(Eigen::Matrix<double, 3, 3, Eigen::RowMajor>(r.data()),
                  Eigen::Vector3d(t.data()));
  EXPECT_GT(pose.translation_mm().z(), 0.0);
  const BopDataset dataset(root);
  const Pose truth = dataset.LoadFrame("test", 0, 0).gt.at(0).pose;
  EXPECT_NEAR(PoseErrors(dataset.LoadEvalModel(kObjId)).AddMm(pose, truth),
              add[0], 0.05);
  fs::remove_all(dir);
}

TEST(EstimateOneFrameExampleTest, MissingForestIsNamedAndExitsWithOne) {
  const std::string dir = testing::ProcessTestDir("estimate_one_frame_test");
  fs::create_directories(dir);
  const std::string missing = dir + "/no_such_forest.bin";
  const std::string log = dir + "/log.txt";
  EXPECT_EQ(testing::RunProgram(
                kExample, POSESYNTH_SOURCE_DIR "/data/lmo " + missing, log),
            1);
  EXPECT_NE(ReadText(log).find(missing + ": cannot open the forest file"),
            std::string::npos)
      << ReadText(log);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace posesynth

#include "posesynth/io/bop_results.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "io_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

TEST(BopResultsTest, RowFormat) {
  Eigen::Matrix3d rotation;
  rotation << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  PoseEstimate estimate;
  estimate.scene_id = 2;
  estimate.im_id = 8;
  estimate.obj_id = 12;
  estimate.score = 0.75;
  estimate.pose = Pose(rotation, Eigen::Vector3d(-24.5, 0.125, 1097));
  estimate.time_s = 1.5;
  EXPECT_EQ(FormatBopResultsRow(estimate),
            "2,8,12,0.75,0 -1 0 1 0 0 0 0 1,-24.5 0.125 1097,1.5");
  EXPECT_STREQ(kBopResultsHeader, "scene_id,im_id,obj_id,score,R,t,time");
}

TEST(BopResultsTest, WriteReadRoundTripIsExact) {
  Rng rng(3);
  std::vector<PoseEstimate> estimates;
  for (int i = 0; i < 20; ++i) {
    PoseEstimate estimate;
    estimate.scene_id = i / 10;
    estimate.im_id = 7 * i;
    estimate.obj_id = 1 + i % 15;
    estimate.score = 1.0 / (i + 3);
    estimate.pose =
        Pose(RandomRotation(rng),
             Eigen::Vector3d(0.1 * i - 1, 1e-3 * i, 650.0 + i / 7.0));
    estimate.time_s = i == 0 ? -1.0 : 0.01 * i;
    estimates.push_back(estimate);
  }
  const io_testing::TempDir dir("bop_results");
  const std::string path = dir.path() + "/out/results.csv";
  WriteBopResults(path, estimates);

  std::ifstream file(path);
  std::string first_line;
  std::getline(file, first_line);
  EXPECT_EQ(first_line, kBopResultsHeader);

  const std::vector<PoseEstimate> back = ReadBopResults(path);
  ASSERT_EQ(back.size(), estimates.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].scene_id, estimates[i].scene_id);
    EXPECT_EQ(back[i].im_id, estimates[i].im_id);
    EXPECT_EQ(back[i].obj_id, estimates[i].obj_id);
    EXPECT_EQ(back[i].score, estimates[i].score);
    EXPECT_EQ(back[i].time_s, estimates[i].time_s);
    EXPECT_EQ(back[i].pose.translation_mm(),
              estimates[i].pose.translation_mm());
    EXPECT_LT((back[i].pose.rotation() - estimates[i].pose.rotation()).norm(),
              1e-14);
  }
}

TEST(BopResultsTest, HeaderIsOptionalAndCrLfAccepted) {
  const io_testing::TempDir dir("bop_results_crlf");
  const std::string path = dir.path() + "/r.csv";
  io_testing::WriteFile(path,
                        "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3,-1\r\n"
                        "\r\n"
                        "4,5,6,0.25,1 0 0 0 -1 0 0 0 -1,4 5 6,2.5\r\n");
  const std::vector<PoseEstimate> estimates = ReadBopResults(path);
  ASSERT_EQ(estimates.size(), 2u);
  EXPECT_EQ(estimates[0].obj_id, 3);
  EXPECT_EQ(estimates[0].time_s, -1.0);
  EXPECT_EQ(estimates[1].scene_id, 4);
  EXPECT_EQ(estimates[1].pose.rotation()(1, 1), -1.0);
  EXPECT_EQ(estimates[1].pose.translation_mm(), Eigen::Vector3d(4, 5, 6));
}

struct Malformed {
  const char* name;
  const char* row;  // written as line 2, after the header
  std::vector<std::string> message_parts;
};

class BopResultsMalformedTest : public ::testing::TestWithParam<Malformed> {};

TEST_P(BopResultsMalformedTest, ErrorNamesFileLineAndProblem) {
  const Malformed& c = GetParam();
  const io_testing::TempDir dir(std::string("bop_results_bad_") + c.name);
  const std::string path = dir.path() + "/results.csv";
  io_testing::WriteFile(path, std::string(kBopResultsHeader) + "\n" + c.row +
                                  "\n" +
                                  "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3,-1\n");
  std::vector<std::string> parts = c.message_parts;
  parts.push_back(path + ":2: ");
  io_testing::ExpectErrorContains([&] { ReadBopResults(path); }, parts);
}

INSTANTIATE_TEST_SUITE_P(
    Rows, BopResultsMalformedTest,
    ::testing::Values(Malformed{"six_columns",
                                "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3",
                                {"6 columns, expected 7"}},
                      Malformed{"eight_columns",
                                "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3,-1,",
                                {"8 columns, expected 7"}},
                      Malformed{"short_rotation",
                                "1,2,3,0.5,1 0 0 0 1 0 0 0,1 2 3,-1",
                                {"column 'R' has 8 values, expected 9"}},
                      Malformed{"long_translation",
                                "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3 4,-1",
                                {"column 't' has 4 values, expected 3"}},
                      Malformed{"nan_translation",
                                "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 nan 3,-1",
                                {"column 't' is not finite"}},
                      Malformed{"nan_score",
                                "1,2,3,NaN,1 0 0 0 1 0 0 0 1,1 2 3,-1",
                                {"column 'score' is not finite"}},
                      Malformed{"word_in_rotation",
                                "1,2,3,0.5,1 0 0 0 one 0 0 0 1,1 2 3,-1",
                                {"column 'R' has 'one', expected a number"}},
                      Malformed{
                          "fractional_obj_id",
                          "1,2,3.5,0.5,1 0 0 0 1 0 0 0 1,1 2 3,-1",
                          {"column 'obj_id' has '3.5', expected an integer"}},
                      Malformed{"empty_time",
                                "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3,",
                                {"column 'time' is empty"}},
                      Malformed{"reflection",
                                "1,2,3,0.5,-1 0 0 0 1 0 0 0 1,1 2 3,-1",
                                {"'R' is not a rotation"}}),
    [](const ::testing::TestParamInfo<Malformed>& info) {
      return std::string(info.param.name);
    });

TEST(BopResultsTest, MissingFileIsAnError) {
  io_testing::ExpectErrorContains(
      [] { ReadBopResults("/nonexistent/results.csv"); },
      {"/nonexistent/results.csv", "missing"});
}

}  // namespace
}  // namespace posesynth

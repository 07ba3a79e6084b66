// End-to-end: the posesynth_eval program on the bundled LM-O frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../app_testing.h"
#include "lmo_perturbed_results.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_eval";

using testing::ReadText;

int RunApp(const std::string& arguments, const std::string& log) {
  return testing::RunProgram(kApp, arguments, log);
}

TEST(PosesynthEvalAppTest, PrintsTheTableAndWritesItsOutputs) {
  const fs::path dir = fs::path(::testing::TempDir()) / "eval_app";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string results = (dir / "results.csv").string();
  WriteBopResults(results, PerturbedLmoEstimates());
  const std::string out = (dir / "out").string();
  const std::string log = (dir / "log.txt").string();
  ASSERT_EQ(RunApp("--dataset=" + kLmoRoot + " --split=test --results=" +
                       results + " --out=" + out + " --objects=1,5,6,10",
                   log),
            0)
      << ReadText(log);
  const std::string printed = ReadText(log);
  EXPECT_NE(printed.find("mean over objects"), std::string::npos) << printed;
  EXPECT_NE(printed.find("30-40%"), std::string::npos) << printed;

  std::ifstream errors(out + "/errors.csv");
  int lines = 0;
  for (std::string line; std::getline(errors, line);) ++lines;
  EXPECT_EQ(lines, 13);  // header + 12 instances

  const nlohmann::json summary =
      nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  EXPECT_DOUBLE_EQ(
      summary.at("all_instances").at("percent_correct").get<double>(), 50.0);
  const cv::Mat plot = cv::imread(out + "/accuracy_vs_occlusion.png");
  EXPECT_EQ(plot.cols, 900);
  EXPECT_EQ(plot.rows, 560);
}

TEST(PosesynthEvalAppTest, BadInputNamesTheFileAndExitsWithOne) {
  const fs::path dir = fs::path(::testing::TempDir()) / "eval_app_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string log = (dir / "log.txt").string();
  const std::string missing = (dir / "missing.csv").string();
  EXPECT_EQ(RunApp("--dataset=" + kLmoRoot + " --results=" + missing +
                       " --out=" + (dir / "out").string(),
                   log),
            1);
  EXPECT_NE(ReadText(log).find(missing), std::string::npos) << ReadText(log);

  const std::string broken = (dir / "broken.csv").string();
  std::ofstream(broken) << "scene_id,im_id,obj_id,score,R,t,time\n2,8,1,x\n";
  EXPECT_EQ(RunApp("--dataset=" + kLmoRoot + " --results=" + broken +
                       " --out=" + (dir / "out").string(),
                   log),
            1);
  EXPECT_NE(ReadText(log).find(broken), std::string::npos) << ReadText(log);

  EXPECT_EQ(RunApp("--dataset=" + kLmoRoot + " --results=" + broken +
                       " --out=" + (dir / "out").string() + " --objects=1,a",
                   log),
            1);
  EXPECT_NE(ReadText(log).find("--objects"), std::string::npos)
      << ReadText(log);
}

// A flagfile with a line of dashes only, or one that includes itself, is
// named with its problem, and the program exits with 1 (it used to abort on
// an uncaught std::out_of_range, and to recurse until the stack overflowed).
TEST(PosesynthEvalAppTest, MalformedFlagfileIsNamedAndExitsWithOne) {
  const fs::path dir = fs::path(::testing::TempDir()) / "eval_app_flagfile";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string log = (dir / "log.txt").string();

  const std::string dashes = (dir / "dashes.flags").string();
  std::ofstream(dashes) << "--eval_unknown=1\n--\n";
  EXPECT_EQ(RunApp("--flagfile=" + dashes, log), 1);
  EXPECT_NE(ReadText(log).find(dashes + ":2: '--' names no flag"),
            std::string::npos)
      << ReadText(log);

  const std::string itself = (dir / "itself.flags").string();
  const std::string other = (dir / "other.flags").string();
  std::ofstream(itself) << "--flagfile=" << other << "\n";
  std::ofstream(other) << "--flagfile=" << itself << "\n";
  EXPECT_EQ(RunApp("--flagfile=" + itself, log), 1);
  EXPECT_NE(ReadText(log).find("flagfile " + itself + " includes itself"),
            std::string::npos)
      << ReadText(log);
}

TEST(PosesynthEvalAppTest, MissingFlagfileIsNamedAndExitsWithOne) {
  const fs::path dir = fs::path(::testing::TempDir()) / "eval_app_no_flagfile";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string log = (dir / "log.txt").string();
  const std::string missing = (dir / "missing.flags").string();
  EXPECT_EQ(RunApp("--flagfile=" + missing, log), 1);
  testing::RecordLoggedError(log, "error_message_1");
  EXPECT_NE(
      ReadText(log).find("posesynth_eval: cannot read flagfile " + missing),
      std::string::npos)
      << ReadText(log);
}

// A split without scenes is named; no table of nothing is printed or
// written.
TEST(PosesynthEvalAppTest, EmptySplitIsNamedAndExitsWithOne) {
  const fs::path dir = fs::path(::testing::TempDir()) / "eval_app_empty_split";
  fs::remove_all(dir);
  fs::create_directories(dir / "dataset" / "test");
  const std::string results = (dir / "results.csv").string();
  WriteBopResults(results, PerturbedLmoEstimates());
  const std::string log = (dir / "log.txt").string();
  const std::string out = (dir / "out").string();
  EXPECT_EQ(RunApp("--dataset=" + (dir / "dataset").string() +
                       " --results=" + results + " --out=" + out,
                   log),
            1);
  testing::RecordLoggedError(log, "error_message_1");
  EXPECT_NE(ReadText(log).find("posesynth_eval: " + (dir / "dataset").string() +
                               "/test: split directory holds no scene"),
            std::string::npos)
      << ReadText(log);
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
}

}  // namespace
}  // namespace posesynth

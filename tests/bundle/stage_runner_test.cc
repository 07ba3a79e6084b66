// RunStage runs a child once, records its time and memory, reuses the
// record on the next call, and names a stage that fails or is killed.

#include "posesynth/bundle/stage_runner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

class StageRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("stage_runner_test_" + std::to_string(getpid())))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int Runs() {
    std::ifstream in(dir_ + "/count");
    std::stringstream text;
    text << in.rdbuf();
    return static_cast<int>(text.str().size());
  }

  std::string dir_;
};

TEST_F(StageRunnerTest, RunsOnceAndReusesItsRecord) {
  const Stage stage{
      "count", {"/bin/sh", "-c", "printf x >> " + dir_ + "/count"}, ""};
  EXPECT_FALSE(StageDone("count", dir_));
  const StageRecord first = RunStage(stage, dir_);
  EXPECT_TRUE(StageDone("count", dir_));
  EXPECT_EQ(Runs(), 1);
  EXPECT_GE(first.wall_s, 0.0);
  EXPECT_GT(first.peak_rss_mb, 0.0);
  EXPECT_EQ(first.command.rfind("/bin/sh -c 'printf x", 0), 0u)
      << first.command;
  const StageRecord second = RunStage(stage, dir_);
  EXPECT_EQ(Runs(), 1);
  EXPECT_EQ(second.command, first.command);
  EXPECT_DOUBLE_EQ(second.wall_s, first.wall_s);
}

TEST_F(StageRunnerTest, FailureAndSignalAreNamedAndNotRecorded) {
  try {
    RunStage({"fails", {"/bin/sh", "-c", "exit 3"}, ""}, dir_);
    FAIL() << "a failing stage passed";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("stage fails failed with exit code 3"),
              std::string::npos)
        << message;
  }
  EXPECT_FALSE(StageDone("fails", dir_));
  try {
    RunStage({"killed", {"/bin/sh", "-c", "kill -9 $$"}, ""}, dir_);
    FAIL() << "a killed stage passed";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("killed by signal 9"),
              std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(StageDone("killed", dir_));
  EXPECT_THROW(RunStage({"absent", {dir_ + "/no_such_program"}, ""}, dir_),
               Error);
}

TEST(QuoteCommandTest, QuotesWhatTheShellWouldSplit) {
  EXPECT_EQ(QuoteCommand({"a", "--b=c,d", "e f", "it's"}),
            "a --b=c,d 'e f' 'it'\\''s'");
  EXPECT_EQ(QuoteCommand({"--forest_eval_split="}), "--forest_eval_split=");
}

}  // namespace
}  // namespace posesynth

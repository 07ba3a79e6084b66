// End-to-end: the posesynth_tune_energy program on bad input, with the
// bundled LM-O frames as its validation split. A forest file that is
// missing, corrupt or not given ends the program with exit code 1 and a
// message that names the problem.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../app_testing.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_tune_energy";
const std::string kLmoRoot = POSESYNTH_SOURCE_DIR "/data/lmo";

using testing::ReadText;

class TuneEnergyAppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ProcessTestDir("tune_energy_app_test");
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the program on the bundled LM-O test split with the forest file;
  // its exit code. The log is in log().
  int Run(const std::string& forest) {
    return testing::RunProgram(
        kApp, "--dataset=" + kLmoRoot + " --split=test --forest=" + forest,
        log());
  }
  std::string log() const { return dir_ + "/log.txt"; }

  std::string dir_;
};

TEST_F(TuneEnergyAppTest, MissingForestIsNamedAndExitsWithOne) {
  const std::string missing = dir_ + "/no_such_forest.bin";
  EXPECT_EQ(Run(missing), 1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find("posesynth_tune_energy: " + missing +
                         ": cannot open the forest file"),
            std::string::npos)
      << printed;
}

TEST_F(TuneEnergyAppTest, CorruptForestIsNamedAndExitsWithOne) {
  const std::string corrupt = dir_ + "/corrupt_forest.bin";
  std::ofstream(corrupt) << "not a forest";
  EXPECT_EQ(Run(corrupt), 1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find("posesynth_tune_energy: " + corrupt +
                         ": not a posesynth forest file"),
            std::string::npos)
      << printed;
}

TEST_F(TuneEnergyAppTest, NoForestIsNamedAndExitsWithOne) {
  EXPECT_EQ(Run(""), 1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find("posesynth_tune_energy: --dataset and --forest are "
                         "required"),
            std::string::npos)
      << printed;
}

// "5x" is refused as by every program (ParseIdList), before any file is
// read.
TEST_F(TuneEnergyAppTest, AnObjectIdThatIsNotAnIntegerIsNamedAndExitsWithOne) {
  EXPECT_EQ(testing::RunProgram(kApp,
                                "--dataset=" + kLmoRoot + " --forest=" + dir_ +
                                    "/unread.bin --objects=1,5x",
                                log()),
            1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find("--objects: '5x' is not an integer id"),
            std::string::npos)
      << printed;
}

}  // namespace
}  // namespace posesynth

// End-to-end: the posesynth_generate program on bad input. A models root
// that is missing or whose models_info.json is corrupt, a split that is
// neither train nor test and a flag value of the wrong type each end the
// program with exit code 1 and a message that names the problem, before
// anything is written; messages are glog's, on stderr.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../app_testing.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_generate";

using testing::ReadText;

class GenerateAppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ProcessTestDir("generate_app_test");
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs the program with the arguments and an output directory of its own;
  // its exit code. The log is in log().
  int Run(const std::string& arguments) {
    return testing::RunProgram(
        kApp, arguments + " --synth_output_dir=" + output(), log());
  }
  std::string output() const { return dir_ + "/out"; }
  std::string log() const { return dir_ + "/log.txt"; }

  std::string dir_;
};

TEST_F(GenerateAppTest, MissingModelsRootIsNamedAndExitsWithOne) {
  const std::string missing = dir_ + "/no_such_models";
  EXPECT_EQ(Run("--synth_models_root=" + missing), 1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find("posesynth_generate: " + missing +
                         ": BOP dataset root is not a directory"),
            std::string::npos)
      << printed;
  EXPECT_FALSE(fs::exists(output()));
}

TEST_F(GenerateAppTest, MessagesAreLoggedToStderr) {
  // glog's lines ("I<date> <time> <thread> <file>:<line>] <message>") on
  // stderr, the settings first; nothing on stdout before the tables.
  const std::string missing = dir_ + "/no_such_models";
  const std::string out = dir_ + "/stdout.txt";
  const std::string err = dir_ + "/stderr.txt";
  EXPECT_EQ(testing::RunProgram(kApp,
                                "--synth_models_root=" + missing +
                                    " --synth_output_dir=" + output(),
                                out, err),
            1);
  EXPECT_EQ(ReadText(out), "");
  const std::string logged = ReadText(err);
  const size_t settings = logged.find("] posesynth_generate, seed 1\n");
  const size_t error = logged.find("] posesynth_generate: " + missing);
  EXPECT_EQ(logged.rfind("I", 0), 0u) << logged;
  EXPECT_NE(settings, std::string::npos) << logged;
  EXPECT_NE(logged.find("--synth_models_root=" + missing), std::string::npos)
      << logged;
  ASSERT_NE(error, std::string::npos) << logged;
  EXPECT_EQ(logged[logged.rfind('\n', error) + 1], 'E') << logged;
  EXPECT_LT(settings, error) << logged;
}

TEST_F(GenerateAppTest, CorruptModelsInfoIsNamedAndExitsWithOne) {
  const std::string root = dir_ + "/corrupt_models";
  fs::create_directories(root + "/models");
  const std::string models_info = root + "/models/models_info.json";
  std::ofstream(models_info) << "{\"1\": {\"diameter\": ";
  EXPECT_EQ(Run("--synth_models_root=" + root), 1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find(models_info + ": not valid JSON"), std::string::npos)
      << printed;
  EXPECT_FALSE(fs::exists(output()));
}

TEST_F(GenerateAppTest, UnknownSplitIsNamedAndExitsWithOne) {
  EXPECT_EQ(Run("--synth_split=sideways"), 1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find("--synth_split must be train or test, not 'sideways'"),
            std::string::npos)
      << printed;
  EXPECT_FALSE(fs::exists(output()));
}

TEST_F(GenerateAppTest, FlagValueOfTheWrongTypeIsNamedAndExitsWithOne) {
  EXPECT_EQ(Run("--synth_num_scenes=many"), 1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find("'many'"), std::string::npos) << printed;
  EXPECT_NE(printed.find("synth_num_scenes"), std::string::npos) << printed;
  EXPECT_FALSE(fs::exists(output()));
}

}  // namespace
}  // namespace posesynth

// End-to-end: the posesynth_generate program on bad input. A models root
// that is missing or whose models_info.json is corrupt, a split that is
// neither train nor test and a flag value of the wrong type each end the
// program with exit code 1 and a message that names the problem, before
// anything is written; messages are glog's, on stderr. A run killed
// (SIGKILL) at random points leaves only whole files, each the one an
// uninterrupted run writes, and no scene that reads without all of its
// files.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "../app_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/core/rng.h"
#include "posesynth/io/bop_dataset.h"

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

TEST_F(GenerateAppTest, LightsOutOfRangeAreNamedAndExitWithOne) {
  for (const char* flag :
       {"--synth_max_lights=5", "--synth_light_color_spread=1"}) {
    EXPECT_EQ(Run(flag), 1) << flag;
    const std::string printed = ReadText(log());
    EXPECT_NE(printed.find("posesynth_generate: ColorNoiseConfig: max_lights "
                           "must lie in [1, 4] and light_color_spread in "
                           "[0, 1)"),
              std::string::npos)
        << flag << ": " << printed;
    EXPECT_FALSE(fs::exists(output()));
  }
}

TEST_F(GenerateAppTest, ObjectColourGainOutOfRangeIsNamedAndExitsWithOne) {
  EXPECT_EQ(Run("--synth_object_color_gain_sigma=2"), 1);
  const std::string printed = ReadText(log());
  EXPECT_NE(printed.find("posesynth_generate: GeneratorConfig: "
                         "object_color_gain_sigma must lie in [0, 1]"),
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

// Two tables of three 160x120 images of two LM-O objects.
std::string TinyTestSplitFlags() {
  return "--synth_models_root=" POSESYNTH_SOURCE_DIR
         "/data/lmo --synth_distractor_roots=" POSESYNTH_SOURCE_DIR
         "/data/lm_extra --synth_obj_ids=1,5 --synth_num_scenes=2"
         " --synth_images_per_scene=3 --synth_width=160 --synth_height=120"
         " --synth_max_render_triangles=3000 --synth_num_primitives=3"
         " --synth_distractors_per_scene=1 --synth_num_threads=2";
}

// What a killed run left in killed, against the uninterrupted run's
// dataset whole: every file but a cut write's ".partial" equals whole's
// file of that name, and every scene that has its scene_camera.json reads
// with all of its images, masks and ground truth.
void ExpectWholeFilesAndScenes(const std::string& killed,
                               const std::string& whole) {
  for (const fs::directory_entry& entry :
       fs::recursive_directory_iterator(killed)) {
    if (!entry.is_regular_file() || entry.path().extension() == ".partial")
      continue;
    const std::string relative =
        fs::relative(entry.path(), killed).generic_string();
    EXPECT_TRUE(ReadText(entry.path().string()) ==
                ReadText(whole + "/" + relative))
        << relative << " is not the uninterrupted run's";
  }
  if (!fs::is_directory(killed + "/test")) return;
  const BopDataset dataset(killed);
  const BopDataset expected(whole);
  for (int scene : dataset.SceneIds("test")) {
    if (!fs::exists(dataset.ScenePath("test", scene) + "/scene_camera.json")) {
      EXPECT_THROW(dataset.ImageIds("test", scene), Error);
      continue;
    }
    ASSERT_EQ(dataset.ImageIds("test", scene),
              expected.ImageIds("test", scene));
    for (int image : dataset.ImageIds("test", scene)) {
      const Frame frame = dataset.LoadFrame("test", scene, image);
      EXPECT_FALSE(frame.rgb.empty());
      EXPECT_FALSE(frame.depth_mm.empty());
      EXPECT_EQ(frame.gt.size(),
                expected.LoadFrame("test", scene, image).gt.size());
      EXPECT_EQ(frame.gt_info.size(), frame.gt.size());
      for (size_t i = 0; i < frame.gt.size(); ++i) {
        EXPECT_TRUE(fs::exists(
            dataset.MaskVisibPath("test", scene, image, static_cast<int>(i))));
      }
    }
  }
}

TEST(GenerateKillTest, KilledRunLeavesWholeFilesAndNoHalfScene) {
  const std::string dir = testing::ProcessTestDir("generate_kill_test");
  const std::string whole = dir + "/whole";
  const std::string killed = dir + "/killed";
  const std::string log = dir + "/log.txt";
  fs::create_directories(dir);
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(
      testing::RunProgram(
          kApp, TinyTestSplitFlags() + " --synth_output_dir=" + whole, log),
      0)
      << ReadText(log);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  ASSERT_TRUE(fs::exists(whole + "/test/000001/scene_camera.json"));

  // Kills at drawn times within an uninterrupted run's length, each into
  // what the one before left.
  Rng rng(7);
  std::uniform_real_distribution<double> when(0.0, seconds);
  for (int kill = 0; kill < 4; ++kill) {
    const double after = when(rng.engine());
    SCOPED_TRACE("killed after " + std::to_string(after) + " s");
    const pid_t pid = testing::StartProgram(
        kApp, TinyTestSplitFlags() + " --synth_output_dir=" + killed, log);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(after));
    testing::KillProgram(pid);
    if (fs::exists(killed)) ExpectWholeFilesAndScenes(killed, whole);
  }
  // Run again, it completes the dataset.
  ASSERT_EQ(
      testing::RunProgram(
          kApp, TinyTestSplitFlags() + " --synth_output_dir=" + killed, log),
      0)
      << ReadText(log);
  ExpectWholeFilesAndScenes(killed, whole);
  EXPECT_TRUE(fs::exists(killed + "/test/000001/scene_camera.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace posesynth

// End-to-end: the posesynth_train_cnn program on a tiny generated dataset of
// the two lm_extra objects (15 to train on, 4 to validate on, as in the
// paper) with a tiny forest and CNN. It writes its weights, checkpoint and
// log, and a stopped run resumed from its checkpoint logs what one
// uninterrupted run logs.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/forest/forest.h"
#include "posesynth/forest/forest_training_data.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/synth/dataset_generator.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_train_cnn";

using testing::ReadText;

int RunApp(const std::string& arguments, const std::string& log) {
  return testing::RunProgram(kApp, arguments, log);
}

// The data rows of a training_log.csv without their last column (the
// step's wall time).
std::vector<std::string> LogRowsWithoutTime(const std::string& path) {
  std::stringstream text(ReadText(path));
  std::string line;
  std::getline(text, line);  // header
  std::vector<std::string> rows;
  while (std::getline(text, line))
    rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

class TrainCnnAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    *dir_ = testing::ProcessTestDir("train_cnn_app_test");
    const std::string root = *dir_ + "/dataset";
    GeneratorConfig config = testing::TinyTablesConfig(
        POSESYNTH_SOURCE_DIR "/data/lm_extra", {4, 15});
    config.distractor_roots = {POSESYNTH_SOURCE_DIR "/data/lmo"};
    config.test.distractors_per_scene = 2;
    config.num_scenes = 6;
    config.images_per_scene = 4;
    GenerateTestSplit(config, root, Rng(1), "test");

    TrainingDataOptions options;
    options.split = "test";
    options.obj_ids = {4, 15};
    options.object_pixels_per_image = 300;
    options.background_pixels_per_image = 300;
    options.max_render_triangles = 3000;
    options.num_threads = 2;
    options.show_progress = false;
    ForestParameters parameters;
    parameters.max_depth = 16;
    parameters.min_samples_per_node = 10;
    parameters.features_per_node = 100;
    parameters.max_offset_pxm = 5.0;
    Forest::Train(BuildTrainingSet(BopDataset(root), options, Rng(2)),
                  parameters, 3, 2, false)
        .Save(*dir_ + "/forest.bin");
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  // configs/small.flags' CNN (40 px input), cut to seconds per step.
  static std::string Flags(int steps, const std::string& output_dir) {
    const std::string dataset = *dir_ + "/dataset";
    return "--flagfile=" POSESYNTH_SOURCE_DIR
           "/configs/small.flags --cnn_train_dataset=" +
           dataset + " --cnn_train_split=test --cnn_val_dataset=" + dataset +
           " --cnn_val_split=test --cnn_forest=" + *dir_ +
           "/forest.bin --cnn_train_max_images=3 --cnn_val_max_images=2"
           " --cnn_validation_interval=2 --cnn_metropolis_steps=20"
           " --cnn_burn_in=5 --num_hypotheses=20 --cnn_threads=1"
           " --cnn_steps=" +
           std::to_string(steps) + " --cnn_output_dir=" + output_dir;
  }

  static inline std::string* dir_ = new std::string();
};

TEST_F(TrainCnnAppTest, ResumedRunLogsWhatOneUninterruptedRunLogs) {
  const std::string whole = *dir_ + "/whole";
  const std::string stopped = *dir_ + "/stopped";
  const std::string log = *dir_ + "/log.txt";
  ASSERT_EQ(RunApp(Flags(3, whole), log), 0) << ReadText(log);
  for (const char* name : {"cnn_weights.pscnn", "checkpoint.pstrain",
                           "training_log.csv", "training_log.png"}) {
    EXPECT_TRUE(fs::exists(whole + "/" + name)) << name;
  }
  EXPECT_NE(ReadText(log).find("best validation accuracy"), std::string::npos)
      << ReadText(log);

  // Two steps, then the same run asked for three: it continues from the
  // checkpoint of step 2.
  ASSERT_EQ(RunApp(Flags(2, stopped), log), 0) << ReadText(log);
  ASSERT_EQ(LogRowsWithoutTime(stopped + "/training_log.csv").size(), 2u);
  ASSERT_EQ(RunApp(Flags(3, stopped), log), 0) << ReadText(log);
  EXPECT_NE(ReadText(log).find("resuming from " + stopped +
                               "/checkpoint.pstrain after step 2"),
            std::string::npos)
      << ReadText(log);
  const std::vector<std::string> expected =
      LogRowsWithoutTime(whole + "/training_log.csv");
  ASSERT_EQ(expected.size(), 3u);
  EXPECT_EQ(LogRowsWithoutTime(stopped + "/training_log.csv"), expected);
}

TEST_F(TrainCnnAppTest, MissingForestIsNamedAndExitsWithOne) {
  const std::string missing = *dir_ + "/no_such_forest.bin";
  const std::string log = *dir_ + "/missing_log.txt";
  EXPECT_EQ(
      RunApp(Flags(1, *dir_ + "/unused") + " --cnn_forest=" + missing, log), 1);
  EXPECT_NE(ReadText(log).find(missing), std::string::npos) << ReadText(log);
}

}  // namespace
}  // namespace posesynth

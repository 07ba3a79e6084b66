// End-to-end: the posesynth_train_cnn program on a tiny generated dataset of
// the two lm_extra objects (15 to train on, 4 to validate on, as in the
// paper) with a tiny forest and CNN. It writes its weights, checkpoint and
// log, a stopped run resumed from its checkpoint logs what one
// uninterrupted run logs, and a run killed (SIGKILL) at random points and
// resumed each time ends with the uninterrupted run's weights file, bit for
// bit, every file it had written whole at each kill.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../app_testing.h"
#include "../shared_test_data.h"
#include "posesynth/cnn/weights_file.h"
#include "posesynth/core/rng.h"
#include "posesynth/train/training_checkpoint.h"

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

// The steps done by the checkpoint at path: 0 when there is none. A
// checkpoint that does not read fails the test.
int CheckpointSteps(const std::string& path) {
  if (!fs::exists(path)) return 0;
  try {
    return ReadCheckpoint(path).step;
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
    return 0;
  }
}

// Every file of a posesynth_train_cnn output directory is whole: the
// checkpoint and the weights read, the log ends its last row and the plot
// decodes. A ".partial" file is a write the kill cut short (the next write
// of that file replaces it); anything else is unexpected.
void ExpectEveryFileWhole(const std::string& dir, const std::string& when) {
  SCOPED_TRACE(when);
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".partial") continue;
    if (name == "checkpoint.pstrain") {
      EXPECT_NO_THROW(ReadCheckpoint(path)) << path;
    } else if (entry.path().extension() == ".pscnn") {
      EXPECT_NO_THROW(ReadWeightsFile(path)) << path;
    } else if (name == "training_log.csv") {
      const std::string text = ReadText(path);
      EXPECT_EQ(text.rfind("step,", 0), 0u) << path;
      EXPECT_EQ(text.back(), '\n') << path;
    } else if (name == "training_log.png") {
      EXPECT_FALSE(cv::imread(path, cv::IMREAD_UNCHANGED).empty()) << path;
    } else {
      ADD_FAILURE() << "unexpected file " << path;
    }
  }
}

class TrainCnnAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The dataset and forest are shared and only read (set-up test
    // TestData.train_cnn_app, tests/data_programs/make_test_data.cc); outputs
    // go to dir_.
    *data_ = testing::SharedTestData("train_cnn_app");
    *dir_ = testing::ProcessTestDir("train_cnn_app_test");
    fs::create_directories(*dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  // configs/small.flags' CNN (40 px input), cut to seconds per step.
  static std::string Flags(int steps, const std::string& output_dir) {
    const std::string dataset = *data_ + "/dataset";
    return "--flagfile=" POSESYNTH_SOURCE_DIR
           "/configs/small.flags --cnn_train_dataset=" +
           dataset + " --cnn_train_split=test --cnn_val_dataset=" + dataset +
           " --cnn_val_split=test --cnn_forest=" + *data_ +
           "/forest.bin --cnn_train_max_images=3 --cnn_val_max_images=2"
           " --cnn_validation_interval=2 --cnn_metropolis_steps=20"
           " --cnn_burn_in=5 --num_hypotheses=20 --cnn_threads=1"
           " --cnn_steps=" +
           std::to_string(steps) + " --cnn_output_dir=" + output_dir;
  }

  static inline std::string* data_ = new std::string();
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

TEST_F(TrainCnnAppTest,
       RunKilledAtRandomPointsEndsWithTheUninterruptedWeights) {
  constexpr int kSteps = 6;
  const std::string run = *dir_ + "/killed";
  const std::string weights = run + "/cnn_weights.pscnn";
  const std::string checkpoint = run + "/checkpoint.pstrain";
  const std::string log = *dir_ + "/killed_log.txt";
  // The uninterrupted run, in the directory the killed one will use (its
  // path is in the weights file's header).
  ASSERT_EQ(RunApp(Flags(kSteps, run), log), 0) << ReadText(log);
  const std::string expected_weights = ReadText(weights);
  const std::vector<std::string> expected_log =
      LogRowsWithoutTime(run + "/training_log.csv");
  ASSERT_FALSE(expected_weights.empty());
  ASSERT_EQ(expected_log.size(), static_cast<size_t>(kSteps));
  double step_seconds = 0.0;
  for (const TrainingLogRow& row : ReadCheckpoint(checkpoint).log)
    step_seconds += row.seconds / kSteps;
  fs::remove_all(run);

  // Four kills, each once the checkpoint has at least a drawn number of
  // steps (0: during start-up) and a drawn delay of up to a step later.
  Rng rng(20);
  std::mt19937_64& draw = rng.engine();
  std::vector<int> after_steps = {0, 1, 2, 3, 4};
  std::shuffle(after_steps.begin(), after_steps.end(), draw);
  after_steps.resize(4);
  std::sort(after_steps.begin(), after_steps.end());
  std::uniform_real_distribution<double> delay(0.0, step_seconds);
  int kills = 0;
  for (int after : after_steps) {
    const pid_t pid = testing::StartProgram(kApp, Flags(kSteps, run), log);
    ASSERT_GT(pid, 0);
    while (testing::ProgramRuns(pid) && CheckpointSteps(checkpoint) < after)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::duration<double>(delay(draw)));
    const int steps = CheckpointSteps(checkpoint);
    // A run that ended before its kill has nothing left to resume.
    if (!testing::KillProgram(pid)) break;
    ++kills;
    if (!fs::exists(run)) continue;  // killed before it made its directory
    ExpectEveryFileWhole(
        run, "killed after step " + std::to_string(steps) + " or later");
  }
  EXPECT_GE(kills, 1);
  ASSERT_EQ(RunApp(Flags(kSteps, run), log), 0) << ReadText(log);
  ExpectEveryFileWhole(run, "after the last run");
  EXPECT_NE(ReadText(log).find("resuming from " + checkpoint + " after step"),
            std::string::npos)
      << ReadText(log);
  EXPECT_TRUE(ReadText(weights) == expected_weights)
      << weights << " differs from the uninterrupted run's";
  EXPECT_EQ(LogRowsWithoutTime(run + "/training_log.csv"), expected_log);
}

TEST_F(TrainCnnAppTest, AveragedRunSavesTheMeanOfItsIterates) {
  // Three steps averaged from step 1, validated after step 2: the saved
  // weights are the mean of the weights after steps 2 and 3, which the
  // checkpoint holds beside the current ones and the validated best (the
  // average of step 2 alone).
  const std::string out = *dir_ + "/averaged";
  const std::string log = *dir_ + "/averaged_log.txt";
  ASSERT_EQ(RunApp(Flags(3, out) + " --cnn_average_from_step=1", log), 0)
      << ReadText(log);
  EXPECT_NE(ReadText(log).find("(the mean of the last 2 steps' weights)"),
            std::string::npos)
      << ReadText(log);
  const TrainingState state = ReadCheckpoint(out + "/checkpoint.pstrain");
  EXPECT_EQ(state.num_averaged, 2);
  EXPECT_EQ(state.best_step, 2);
  const WeightsBlock saved = ReadWeightsFile(out + "/cnn_weights.pscnn");
  EXPECT_EQ(saved.parameters, state.averaged_parameters);
  EXPECT_NE(saved.parameters, state.parameters);
  EXPECT_NE(saved.parameters, state.best_parameters);
}

TEST_F(TrainCnnAppTest, MissingForestIsNamedAndExitsWithOne) {
  const std::string missing = *dir_ + "/no_such_forest.bin";
  const std::string log = *dir_ + "/missing_log.txt";
  EXPECT_EQ(
      RunApp(Flags(1, *dir_ + "/unused") + " --cnn_forest=" + missing, log), 1);
  EXPECT_NE(ReadText(log).find(missing), std::string::npos) << ReadText(log);
}

TEST_F(TrainCnnAppTest, AnAverageAfterTheLastStepIsNamedAndExitsWithOne) {
  // Before anything is loaded: the run would otherwise save its last
  // weights, not the average it was asked for.
  const std::string log = *dir_ + "/late_average_log.txt";
  EXPECT_EQ(
      RunApp(Flags(3, *dir_ + "/unused_average") + " --cnn_average_from_step=3",
             log),
      1);
  EXPECT_NE(ReadText(log).find("--cnn_average_from_step=3: the average must "
                               "start before the last step (below "
                               "--cnn_steps=3)"),
            std::string::npos)
      << ReadText(log);
  EXPECT_FALSE(fs::exists(*dir_ + "/unused_average/checkpoint.pstrain"));
}

TEST_F(TrainCnnAppTest, AProbabilityDropoutAboveOneIsNamedAndExitsWithOne) {
  const std::string log = *dir_ + "/dropout_log.txt";
  EXPECT_EQ(RunApp(Flags(1, *dir_ + "/unused_dropout") +
                       " --cnn_probability_dropout=1.5",
                   log),
            1);
  EXPECT_NE(ReadText(log).find("--cnn_probability_dropout must be in [0, 1]"),
            std::string::npos)
      << ReadText(log);
}

TEST_F(TrainCnnAppTest, UnknownGlobalPoolIsNamedAndExitsWithOne) {
  const std::string log = *dir_ + "/unknown_pool_log.txt";
  EXPECT_EQ(
      RunApp(Flags(1, *dir_ + "/unused_pool") + " --cnn_global_pool=average",
             log),
      1);
  testing::RecordLoggedError(log, "error_message_1");
  EXPECT_NE(ReadText(log).find("posesynth_train_cnn: global pool 'average' is "
                               "neither 'max' (the paper's) nor 'mean'"),
            std::string::npos)
      << ReadText(log);
}

// A checkpoint written by a network of other widths is named with both
// architectures, not loaded into this one.
TEST_F(TrainCnnAppTest, CheckpointOfAnotherArchitectureIsNamedAndExitsWithOne) {
  const std::string run = *dir_ + "/other_architecture";
  const std::string log = *dir_ + "/other_architecture_log.txt";
  ASSERT_EQ(RunApp(Flags(1, run), log), 0) << ReadText(log);
  EXPECT_EQ(RunApp(Flags(2, run) + " --cnn_fc2=7", log), 1);
  testing::RecordLoggedError(log, "error_message_1");
  EXPECT_NE(ReadText(log).find("posesynth_train_cnn: " + run +
                               "/checkpoint.pstrain: checkpoint of "
                               "architecture "),
            std::string::npos)
      << ReadText(log);
}

// Nor one of the other global pool: the same widths, other features.
TEST_F(TrainCnnAppTest, CheckpointOfTheOtherGlobalPoolIsNamedAndExitsWithOne) {
  const std::string run = *dir_ + "/other_pool";
  const std::string log = *dir_ + "/other_pool_log.txt";
  ASSERT_EQ(RunApp(Flags(1, run) + " --cnn_global_pool=max", log), 0)
      << ReadText(log);
  EXPECT_EQ(RunApp(Flags(2, run) + " --cnn_global_pool=mean", log), 1);
  EXPECT_NE(ReadText(log).find("-maxpool, fc 32-32-1, the network is"),
            std::string::npos)
      << ReadText(log);
  EXPECT_NE(ReadText(log).find("-meanpool, fc"), std::string::npos)
      << ReadText(log);
}

}  // namespace
}  // namespace posesynth

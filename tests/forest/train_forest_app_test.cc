// End-to-end: the posesynth_train_forest program on a tiny BOP dataset of one
// real LM-O model (set-up test TestData.train_forest_app). It trains, saves a
// forest that loads, writes its statistics, and --forest_visualize writes the
// images of Krull et al. 2015, Fig. 2b beside the ground-truth coordinates; bad
// input ends with exit code 1 and a message naming the file. Training does not
// resume, and says so: a run killed while training leaves no forest, and
// the run after it trains the uninterrupted run's forest from the start.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <thread>

#include "../app_testing.h"
#include "../shared_test_data.h"
#include "posesynth/core/rng.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/image_io.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_train_forest";
constexpr int kObjId = 8;  // LM-O driller

using testing::ReadText;

int RunApp(const std::string& arguments, const std::string& log) {
  return testing::RunProgram(kApp, arguments, log);
}

class TrainForestAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The dataset is shared and only read (set-up test
    // TestData.train_forest_app, tests/data_programs/make_test_data.cc);
    // outputs go to dir_.
    *data_ = testing::SharedTestData("train_forest_app");
    *dir_ = testing::ProcessTestDir("train_forest_app_test");
    fs::create_directories(*dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  static std::string Flags() {
    return "--forest_dataset=" + *data_ +
           "/dataset --forest_num_trees=2 --forest_max_depth=8"
           " --forest_min_samples_per_node=10 --forest_features_per_node=20"
           " --forest_max_offset_pxm=5 --forest_object_pixels_per_image=200"
           " --forest_background_pixels_per_image=200"
           " --forest_max_render_triangles=3000 --forest_num_threads=2";
  }

  static inline std::string* data_ = new std::string();
  static inline std::string* dir_ = new std::string();
};

TEST_F(TrainForestAppTest, TrainsSavesAndVisualisesBesideTheTruth) {
  const std::string forest_path = *dir_ + "/forest.bin";
  const std::string png_dir = *dir_ + "/png";
  const std::string log = *dir_ + "/log.txt";
  ASSERT_EQ(RunApp(Flags() + " --forest_output=" + forest_path +
                       " --forest_visualize=" + png_dir +
                       " --forest_visualize_images=1",
                   log),
            0)
      << ReadText(log);

  const Forest forest = Forest::Load(forest_path);
  EXPECT_EQ(forest.trees().size(), 2u);
  ASSERT_EQ(forest.objects().size(), 1u);
  EXPECT_EQ(forest.objects()[0].obj_id, kObjId);
  const nlohmann::json stats =
      nlohmann::json::parse(ReadText(forest_path + ".json"));
  ASSERT_EQ(stats["evaluation"]["objects"].size(), 1u);
  EXPECT_EQ(stats["evaluation"]["objects"][0]["obj_id"], kObjId);

  const std::string prefix = png_dir + "/000000_000000_obj8";
  const cv::Mat probability =
      cv::imread(prefix + "_probability.png", cv::IMREAD_UNCHANGED);
  const cv::Mat truth =
      cv::imread(prefix + "_truth_coordinates.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(probability.empty());
  ASSERT_FALSE(truth.empty());
  ASSERT_EQ(probability.size(), cv::Size(160, 120));
  ASSERT_EQ(truth.size(), cv::Size(160, 120));
  EXPECT_FALSE(
      cv::imread(png_dir + "/000000_000000_rgb.png", cv::IMREAD_COLOR).empty());

  // The truth is drawn on the visible pixels of the driller, mask_visib,
  // and nowhere else (a pixel whose coordinate is the box corner (0, 0, 0)
  // would be black, hence not ==).
  const BopDataset dataset(*data_ + "/dataset");
  const cv::Mat visible =
      cv::imread(dataset.MaskVisibPath("test", 0, 0, 0), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(dataset.LoadFrame("test", 0, 0).gt[0].obj_id, kObjId);
  cv::Mat truth_drawn;
  cv::cvtColor(truth, truth_drawn, cv::COLOR_BGR2GRAY);
  truth_drawn = truth_drawn > 0;
  const int visible_pixels = cv::countNonZero(visible);
  ASSERT_GT(visible_pixels, 100);
  EXPECT_GE(cv::countNonZero(truth_drawn & visible), 0.95 * visible_pixels);
  EXPECT_EQ(cv::countNonZero(truth_drawn & (visible == 0)), 0);

  // Each tree's coordinates and the combined ones are drawn only where
  // p > 0.5 (Fig. 2b).
  for (const std::string name : {"tree0", "tree1", "combined"}) {
    const cv::Mat coordinates =
        cv::imread(prefix + "_" + name + "_coordinates.png", cv::IMREAD_COLOR);
    ASSERT_EQ(coordinates.size(), cv::Size(160, 120)) << name;
    cv::Mat drawn;
    cv::cvtColor(coordinates, drawn, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::countNonZero((drawn > 0) & (probability <= 127)), 0) << name;
  }
}

TEST_F(TrainForestAppTest, SaysItDoesNotResume) {
  const std::string log = *dir_ + "/log_help.txt";
  RunApp("--help", log);
  EXPECT_NE(ReadText(log).find("Training does not resume"), std::string::npos)
      << ReadText(log);
}

TEST_F(TrainForestAppTest, RunKilledWhileTrainingLeavesAWholeForestOrNone) {
  const std::string whole = *dir_ + "/whole_forest.bin";
  const std::string killed = *dir_ + "/killed_forest.bin";
  const std::string log = *dir_ + "/log_killed.txt";
  const std::string flags = Flags() + " --forest_num_trees=3";
  ASSERT_EQ(RunApp(flags + " --forest_output=" + whole, log), 0)
      << ReadText(log);
  const std::string saying =
      "training does not resume: " + killed +
      " is written once all 3 trees "
      "are trained, and an interrupted run restarts from the first tree";
  const double train_seconds =
      nlohmann::json::parse(ReadText(whole + ".json"))["training"]["seconds"];

  // Killed at a drawn time within a training's length after it says so,
  // twice: the forest file is whole or absent.
  Rng rng(3);
  std::uniform_real_distribution<double> delay(0.0, train_seconds);
  for (int kill = 0; kill < 2; ++kill) {
    const pid_t pid =
        testing::StartProgram(kApp, flags + " --forest_output=" + killed, log);
    ASSERT_GT(pid, 0);
    while (testing::ProgramRuns(pid) &&
           ReadText(log).find(saying) == std::string::npos) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(
        std::chrono::duration<double>(delay(rng.engine())));
    testing::KillProgram(pid);
    EXPECT_NE(ReadText(log).find(saying), std::string::npos) << ReadText(log);
    if (fs::exists(killed)) {
      EXPECT_TRUE(ReadText(killed) == ReadText(whole))
          << killed << " is not whole";
    }
    if (fs::exists(killed + ".json")) {
      EXPECT_TRUE(nlohmann::json::accept(ReadText(killed + ".json")));
    }
  }
  ASSERT_EQ(RunApp(flags + " --forest_output=" + killed, log), 0)
      << ReadText(log);
  EXPECT_TRUE(ReadText(killed) == ReadText(whole))
      << killed << " is not the uninterrupted run's forest";
}

// A mask_visib of another size than its frame, in the training split (no
// forest is written) or in the evaluation split: named, exit code 1.
TEST_F(TrainForestAppTest, MaskOfAnotherSizeIsNamedAndExitsWithOne) {
  for (const std::string split : {"train", "test"}) {
    SCOPED_TRACE(split);
    const std::string root = *dir_ + "/bad_mask_" + split;
    fs::remove_all(root);
    fs::copy(*data_ + "/dataset", root, fs::copy_options::recursive);
    const std::string mask = BopDataset(root).MaskVisibPath(split, 0, 0, 0);
    WriteMaskImage(mask, cv::Mat(60, 80, CV_8UC1, cv::Scalar(255)));
    const std::string forest = root + "/forest.bin";
    const std::string log = root + "/log.txt";
    EXPECT_EQ(RunApp(Flags() + " --forest_dataset=" + root +
                         " --forest_output=" + forest,
                     log),
              1);
    testing::RecordLoggedError(log, "error_message_" + split);
    EXPECT_NE(ReadText(log).find("posesynth_train_forest: " + mask +
                                 " is 80x60 but the image is 160x120"),
              std::string::npos)
        << ReadText(log);
    if (split == "train") {
      EXPECT_FALSE(fs::exists(forest));
    }
  }
}

TEST_F(TrainForestAppTest, MissingDatasetIsNamedAndExitsWithOne) {
  const std::string log = *dir_ + "/log_missing.txt";
  EXPECT_EQ(
      RunApp("--forest_dataset=" + *dir_ +
                 "/no_such_dataset --forest_output=" + *dir_ + "/never.bin",
             log),
      1);
  const std::string printed = ReadText(log);
  EXPECT_NE(printed.find("posesynth_train_forest: "), std::string::npos)
      << printed;
  EXPECT_NE(printed.find("no_such_dataset"), std::string::npos) << printed;
  EXPECT_FALSE(fs::exists(*dir_ + "/never.bin"));
}

}  // namespace
}  // namespace posesynth

// End-to-end: posesynth_eval --targets on the bundled real LM-O frames with a
// depth made from their ground truth (posesynth_stand_in_depth). The truth
// itself scores AR 1 on every target visible at least 10%; the perturbed
// estimates of lmo_perturbed_results.h score less on each error; a targets
// file naming an image the split lacks, and results of an object no target
// asks for, are named with exit code 1.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../app_testing.h"
#include "lmo_perturbed_results.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_targets.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;

const std::string kEval = POSESYNTH_BINARY_DIR "/posesynth_eval";

class Bop19EvalAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    *dir_ = testing::ProcessTestDir("bop19_eval_app_test");
    fs::create_directories(*dir_);
    ASSERT_EQ(
        testing::RunProgram(POSESYNTH_BINARY_DIR "/posesynth_stand_in_depth",
                            "--dataset=" + kLmoRoot + " --output_dir=" + Data(),
                            *dir_ + "/stand_in.log"),
        0)
        << ReadText(*dir_ + "/stand_in.log");
    // Every annotated object of every frame is a target, once.
    const BopDataset dataset(Data());
    std::vector<BopTarget> targets;
    for (int im_id : dataset.ImageIds("test", 2)) {
      for (const GroundTruthInstance& gt :
           dataset.LoadFrame("test", 2, im_id).gt) {
        targets.push_back({2, im_id, gt.obj_id, 1});
      }
    }
    WriteBopTargets(Targets(), targets);
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  static std::string Data() { return *dir_ + "/real"; }
  static std::string Targets() { return *dir_ + "/targets.json"; }

  static nlohmann::json Evaluate(const std::vector<PoseEstimate>& estimates,
                                 const std::string& name,
                                 const std::string& flags = "") {
    const std::string results = *dir_ + "/" + name + ".csv";
    WriteBopResults(results, estimates);
    const std::string out = *dir_ + "/" + name;
    EXPECT_EQ(testing::RunProgram(
                  kEval,
                  "--dataset=" + Data() + " --split=test --results=" + results +
                      " --out=" + out + " --targets=" + Targets() + " " + flags,
                  out + ".log"),
              0)
        << ReadText(out + ".log");
    return nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  }

  static inline std::string* dir_ = new std::string;
};

TEST_F(Bop19EvalAppTest, TheTruthScoresOneAndPerturbedEstimatesLess) {
  const BopDataset dataset(Data());
  std::vector<PoseEstimate> truths;
  for (int im_id : dataset.ImageIds("test", 2)) {
    for (const GroundTruthInstance& gt :
         dataset.LoadFrame("test", 2, im_id).gt) {
      PoseEstimate estimate;
      estimate.scene_id = 2;
      estimate.im_id = im_id;
      estimate.obj_id = gt.obj_id;
      estimate.score = 1.0;
      estimate.pose = gt.pose;
      truths.push_back(estimate);
    }
  }
  const nlohmann::json truth = Evaluate(truths, "truth").at("bop19");
  EXPECT_GT(truth.at("num_targets").get<int>(), 15);
  for (const char* key : {"ar", "ar_vsd", "ar_mssd", "ar_mspd"}) {
    EXPECT_NEAR(truth.at(key).get<double>(), 1.0, 1e-9) << key;
  }
  EXPECT_TRUE(fs::is_regular_file(*dir_ + "/truth/bop19_errors.csv"));
  const cv::Mat plot = cv::imread(*dir_ + "/truth/recall_vs_threshold.png");
  EXPECT_EQ(plot.cols, 1200);

  const nlohmann::json perturbed =
      Evaluate(PerturbedLmoEstimates(), "perturbed").at("bop19");
  for (const char* key : {"ar_vsd", "ar_mssd", "ar_mspd"}) {
    EXPECT_LT(perturbed.at(key).get<double>(), 0.9) << key;
    EXPECT_GT(perturbed.at(key).get<double>(), 0.0) << key;
  }
}

TEST_F(Bop19EvalAppTest, TheErrorsDoNotDependOnTheThreads) {
  Evaluate(PerturbedLmoEstimates(), "one_thread", "--threads=1");
  Evaluate(PerturbedLmoEstimates(), "two_threads", "--threads=2");
  const std::string one = ReadText(*dir_ + "/one_thread/bop19_errors.csv");
  EXPECT_GT(one.size(), 100u);
  EXPECT_EQ(one, ReadText(*dir_ + "/two_threads/bop19_errors.csv"));
}

TEST_F(Bop19EvalAppTest, BadTargetsAndResultsAreNamed) {
  const std::string missing_image = *dir_ + "/missing_image.json";
  WriteBopTargets(missing_image, {{2, 9999, 1, 1}});
  const std::string results = *dir_ + "/one.csv";
  WriteBopResults(results, PerturbedLmoEstimates());
  const std::string flags = "--dataset=" + Data() +
                            " --split=test --results=" + results +
                            " --out=" + *dir_ + "/bad";
  const std::string log = *dir_ + "/bad.log";
  EXPECT_EQ(
      testing::RunProgram(kEval, flags + " --targets=" + missing_image, log),
      1);
  EXPECT_NE(ReadText(log).find(missing_image + ": image 9999 of scene 2 is "
                                               "not in"),
            std::string::npos)
      << ReadText(log);
  testing::RecordLoggedError(log, "targets_image_missing");
  // Targets of object 1 only: the estimates of objects 5, 6 and 10 are of
  // no target.
  const std::string only_ape = *dir_ + "/only_ape.json";
  WriteBopTargets(only_ape, {{2, 8, 1, 1}});
  EXPECT_EQ(testing::RunProgram(kEval, flags + " --targets=" + only_ape, log),
            1);
  EXPECT_NE(ReadText(log).find(results + ": an estimate of object 5"),
            std::string::npos)
      << ReadText(log);
  testing::RecordLoggedError(log, "results_object_no_target");
}

}  // namespace
}  // namespace posesynth

#include "posesynth/eval/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lmo_perturbed_results.h"
#include "posesynth/core/error.h"
#include "posesynth/io/bop_results.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

struct Expected {
  int im_id, obj_id, gt_index;
  double visib_fract;  // from scene_gt_info.json
  bool has_estimate, correct;
};

// See PerturbedLmoEstimates().
const std::vector<Expected> kExpected = {
    {8, 1, 0, 0.6825095057034221, true, true},
    {8, 5, 1, 0.8959843837144451, true, false},
    {8, 6, 2, 0.9841752891052952, false, false},
    {8, 10, 5, 0.38661930136175254, true, true},
    {499, 1, 0, 0.3519140362659503, true, true},
    {499, 5, 1, 0.6882229232386962, true, true},
    {499, 6, 2, 0.5146198830409356, true, false},
    {499, 10, 5, 0.8815350389321468, false, false},
    {1071, 1, 0, 0.9994720168954594, false, false},
    {1071, 5, 1, 0.379740980573543, true, true},
    {1071, 6, 2, 0.7209003215434083, true, false},
    {1071, 10, 5, 0.693033381712627, true, true},
};

Evaluation EvaluatePerturbed() {
  EvaluationOptions options;
  options.obj_ids = kPerturbedObjects;
  return EvaluatePoseEstimates(BopDataset(kLmoRoot), PerturbedLmoEstimates(),
                               options);
}

TEST(EvaluationTest, PerturbedGroundTruthOnRealLmoFrames) {
  const Evaluation evaluation = EvaluatePerturbed();
  ASSERT_EQ(evaluation.instances.size(), kExpected.size());
  EXPECT_EQ(evaluation.num_unmatched_estimates, 1);
  EXPECT_EQ(evaluation.num_ignored_estimates, 2);
  EXPECT_DOUBLE_EQ(evaluation.correct_fraction_of_diameter, 0.1);
  for (size_t i = 0; i < kExpected.size(); ++i) {
    const InstanceEvaluation& actual = evaluation.instances[i];
    const Expected& expected = kExpected[i];
    SCOPED_TRACE("image " + std::to_string(expected.im_id) + " obj " +
                 std::to_string(expected.obj_id));
    EXPECT_EQ(actual.scene_id, 2);
    EXPECT_EQ(actual.im_id, expected.im_id);
    EXPECT_EQ(actual.obj_id, expected.obj_id);
    EXPECT_EQ(actual.gt_index, expected.gt_index);
    EXPECT_DOUBLE_EQ(actual.visib_fract, expected.visib_fract);
    EXPECT_EQ(actual.has_estimate, expected.has_estimate);
    EXPECT_EQ(actual.correct, expected.correct);
    EXPECT_EQ(std::isnan(actual.add_mm), !expected.has_estimate);
    EXPECT_EQ(std::isnan(actual.mspd_px), !expected.has_estimate);
  }
  const auto& at = [&](size_t i) { return evaluation.instances[i]; };
  // Image 8: the (3, 4, 0) shift, the best-scored of the two estimates.
  EXPECT_NEAR(at(0).add_mm, 5.0, 1e-6);
  // ADD-S may find other vertices nearer than the shifted one.
  EXPECT_GT(at(0).adds_mm, 0.0);
  EXPECT_LE(at(0).adds_mm, 5.0 + 1e-6);
  EXPECT_NEAR(at(0).mssd_mm, 5.0, 1e-6);
  EXPECT_NEAR(at(0).translation_error_mm, 5.0, 1e-9);
  EXPECT_NEAR(at(0).rotation_error_deg, 0.0, 1e-4);
  EXPECT_DOUBLE_EQ(at(0).score, 0.9);
  EXPECT_NEAR(at(1).add_mm, 0.2 * 201.404, 1e-6);
  // The egg box flipped by its symmetry: large ADD, small ADD-S, MSSD 0.
  EXPECT_GT(at(3).add_mm, 0.25 * 164.628);
  EXPECT_LT(at(3).adds_mm, 0.03 * 164.628);
  EXPECT_LT(at(3).mssd_mm, 1e-6);
  EXPECT_LT(at(3).mspd_px, 1e-6);
  // Exact estimates.
  EXPECT_NEAR(at(4).add_mm, 0.0, 1e-9);
  EXPECT_NEAR(at(4).mspd_px, 0.0, 1e-9);
  // 60 degrees about the model's z axis; its ADD is above 10% of 154.546.
  EXPECT_NEAR(at(6).rotation_error_deg, 60.0, 1e-6);
  EXPECT_NEAR(at(6).translation_error_mm, 0.0, 1e-9);
  EXPECT_GT(at(6).add_mm, 15.4546);
  // Just below and just above the threshold.
  EXPECT_NEAR(at(9).add_mm, 0.099 * 201.404, 1e-6);
  EXPECT_NEAR(at(10).add_mm, 0.101 * 154.546, 1e-6);
}

TEST(EvaluationTest, AllObjectsByDefaultMissingOnesCountWrong) {
  const Evaluation evaluation = EvaluatePoseEstimates(
      BopDataset(kLmoRoot), PerturbedLmoEstimates(), EvaluationOptions());
  // 3 images x 8 objects; the obj 8 estimate is now evaluated (exact).
  ASSERT_EQ(evaluation.instances.size(), 24u);
  EXPECT_EQ(evaluation.num_ignored_estimates, 1);
  int correct = 0, with_estimate = 0;
  for (const auto& instance : evaluation.instances) {
    correct += instance.correct;
    with_estimate += instance.has_estimate;
  }
  EXPECT_EQ(correct, 7);
  EXPECT_EQ(with_estimate, 10);
}

TEST(EvaluationTest, ResultsCsvRoundTripGivesTheSameEvaluation) {
  const std::string path = ::testing::TempDir() + "/eval_results.csv";
  WriteBopResults(path, PerturbedLmoEstimates());
  EvaluationOptions options;
  options.obj_ids = kPerturbedObjects;
  options.scene_ids = {2};
  const Evaluation evaluation = EvaluatePoseEstimates(
      BopDataset(kLmoRoot), ReadBopResults(path), options);
  const Evaluation direct = EvaluatePerturbed();
  ASSERT_EQ(evaluation.instances.size(), direct.instances.size());
  for (size_t i = 0; i < direct.instances.size(); ++i) {
    EXPECT_EQ(evaluation.instances[i].correct, direct.instances[i].correct);
    if (direct.instances[i].has_estimate) {
      // BOP files keep about 8 digits.
      EXPECT_NEAR(evaluation.instances[i].add_mm, direct.instances[i].add_mm,
                  1e-3);
    }
  }
}

// One shard's images: the others are neither instances nor their
// estimates counted (the estimates there are ignored, not unmatched).
TEST(EvaluationTest, ChosenImagesAloneAreEvaluated) {
  EvaluationOptions options;
  options.obj_ids = kPerturbedObjects;
  options.images = {{2, 8}, {2, 1071}};
  const Evaluation evaluation = EvaluatePoseEstimates(
      BopDataset(kLmoRoot), PerturbedLmoEstimates(), options);
  const Evaluation all = EvaluatePerturbed();
  ASSERT_EQ(evaluation.instances.size(), 8u);
  size_t k = 0;
  for (const InstanceEvaluation& instance : all.instances) {
    if (instance.im_id == 499) continue;
    EXPECT_EQ(evaluation.instances[k].im_id, instance.im_id);
    EXPECT_EQ(evaluation.instances[k].obj_id, instance.obj_id);
    EXPECT_EQ(evaluation.instances[k].correct, instance.correct);
    ++k;
  }
  // Every estimate is matched to an instance, unmatched or ignored; those
  // of image 499 are ignored.
  const std::vector<PoseEstimate> estimates = PerturbedLmoEstimates();
  int estimates_in_499 = 0;
  for (const PoseEstimate& estimate : estimates) {
    estimates_in_499 += estimate.im_id == 499;
  }
  EXPECT_GT(estimates_in_499, 0);
  EXPECT_GE(evaluation.num_ignored_estimates, estimates_in_499);
  int matched = 0;
  for (const InstanceEvaluation& instance : evaluation.instances) {
    matched += instance.has_estimate;
  }
  EXPECT_EQ(matched + evaluation.num_unmatched_estimates +
                evaluation.num_ignored_estimates,
            static_cast<int>(estimates.size()));
}

TEST(EvaluationTest, RejectsScenesAndObjectsTheDatasetLacks) {
  const BopDataset dataset(kLmoRoot);
  EvaluationOptions options;
  options.scene_ids = {7};
  try {
    EvaluatePoseEstimates(dataset, {}, options);
    FAIL() << "no error for scene 7";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("no scene 7"), std::string::npos)
        << error.what();
  }
  options.scene_ids.clear();
  options.obj_ids = {99};
  try {
    EvaluatePoseEstimates(dataset, {}, options);
    FAIL() << "no error for obj 99";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("models_info.json"),
              std::string::npos)
        << error.what();
  }
}

// A split without scenes, or scenes without an instance of the objects,
// is refused rather than evaluated as a table of nothing.
TEST(EvaluationTest, RefusesToEvaluateNothing) {
  const fs::path root = fs::path(::testing::TempDir()) / "evaluation_nothing";
  fs::remove_all(root);
  fs::create_directories(root / "test");
  try {
    EvaluatePoseEstimates(BopDataset(root.string()), {}, EvaluationOptions());
    FAIL() << "no error for a split without scenes";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()),
              root.string() +
                  "/test: split directory holds no scene (no <scene_id>/ "
                  "directory)");
  }
  // Scene 2 of LM-O without any annotation left.
  const fs::path scene = root / "test" / "000002";
  fs::create_directories(scene);
  fs::create_directories(root / "models");
  fs::copy_file(fs::path(kLmoRoot) / "models" / "models_info.json",
                root / "models" / "models_info.json");
  fs::copy_file(fs::path(kLmoRoot) / "test" / "000002" / "scene_camera.json",
                scene / "scene_camera.json");
  std::ofstream(scene / "scene_gt.json") << "{}\n";
  EvaluationOptions options;
  options.obj_ids = {1, 5};
  try {
    EvaluatePoseEstimates(BopDataset(root.string()), {}, options);
    FAIL() << "no error for a split without instances";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()),
              root.string() +
                  "/test: no ground-truth instance of objects 1,5 to evaluate");
  }
  fs::remove_all(root);
}

// A copy of the scene's JSON files with obj 1's model, in a temporary root.
std::string CopyDataset(const std::string& name) {
  const fs::path root = fs::path(::testing::TempDir()) / name;
  fs::remove_all(root);
  const fs::path scene = root / "test" / "000002";
  fs::create_directories(scene);
  fs::create_directories(root / "models");
  fs::create_directories(root / "models_eval");
  const fs::path source(kLmoRoot);
  fs::copy_file(source / "camera.json", root / "camera.json");
  fs::copy_file(source / "models" / "models_info.json",
                root / "models" / "models_info.json");
  fs::copy_file(source / "models_eval" / "obj_000001.ply",
                root / "models_eval" / "obj_000001.ply");
  for (const char* file : {"scene_gt.json", "scene_camera.json"}) {
    fs::copy_file(source / "test" / "000002" / file, scene / file);
  }
  return root.string();
}

TEST(EvaluationTest, WithoutSceneGtInfoVisibilityIsUnknown) {
  const std::string root = CopyDataset("eval_no_gt_info");
  EvaluationOptions options;
  options.obj_ids = {1};
  const Evaluation evaluation =
      EvaluatePoseEstimates(BopDataset(root), PerturbedLmoEstimates(), options);
  ASSERT_EQ(evaluation.instances.size(), 3u);
  for (const auto& instance : evaluation.instances) {
    EXPECT_TRUE(std::isnan(instance.visib_fract));
  }
  EXPECT_TRUE(evaluation.instances[0].correct);
}

TEST(EvaluationTest, SceneGtInfoOfTheWrongLengthNamesTheFile) {
  const std::string root = CopyDataset("eval_bad_gt_info");
  std::ofstream(root + "/test/000002/scene_gt_info.json")
      << R"({"8": [], "499": [], "1071": []})";
  EvaluationOptions options;
  options.obj_ids = {1};
  try {
    EvaluatePoseEstimates(BopDataset(root), {}, options);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("scene_gt_info.json"),
              std::string::npos)
        << error.what();
  }
}

TEST(EvaluationTest, WritesOneCsvRowPerInstance) {
  const Evaluation evaluation = EvaluatePerturbed();
  const std::string path = ::testing::TempDir() + "/eval_csv/sub/errors.csv";
  WriteInstanceEvaluationsCsv(path, evaluation.instances);
  std::ifstream file(path);
  std::string line;
  ASSERT_TRUE(std::getline(file, line));
  EXPECT_EQ(line, kInstanceEvaluationsCsvHeader);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(file, line)) {
    std::vector<std::string> columns;
    std::stringstream stream(line);
    std::string column;
    while (std::getline(stream, column, ',')) columns.push_back(column);
    ASSERT_EQ(columns.size(), 13u) << line;
    rows.push_back(columns);
  }
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[0][0], "2");
  EXPECT_EQ(rows[0][1], "8");
  EXPECT_EQ(rows[0][2], "1");
  EXPECT_NEAR(std::stod(rows[0][5]), 5.0, 1e-6);   // add_mm
  EXPECT_NEAR(std::stod(rows[0][10]), 5.0, 1e-6);  // translation_error_mm
  EXPECT_EQ(rows[0][12], "1");
  EXPECT_EQ(rows[2][5], "nan");  // obj 6 in image 8 is missing
  EXPECT_EQ(rows[2][12], "0");
  EXPECT_NEAR(std::stod(rows[2][11]), 0.9841752891052952, 1e-8);
  EXPECT_THROW(WriteInstanceEvaluationsCsv("/proc/no/such/dir/errors.csv", {}),
               Error);
}

}  // namespace
}  // namespace posesynth

// End-to-end: posesynth_train_models makes a bundle at tiny sizes from a
// folder of three plain meshes unlike LM-O's (a grey CAD box without any
// colour, a box in OBJ + MTL with a texture image, and a scan above the
// render limit, decimated for rendering and kept whole for evaluation),
// posesynth_estimate --bundle estimates with it alone (flags on the command
// line still override it), a run killed mid-way resumes and reuses its finished
// stages, and each bad input ends a program with exit code 1 and a message
// naming the file, nothing the user had overwritten.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>
#include <vector>

#include "../app_testing.h"
#include "posesynth/bundle/model_bundle.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_results.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;

const std::string kTrain = POSESYNTH_BINARY_DIR "/posesynth_train_models";
const std::string kEstimate = POSESYNTH_BINARY_DIR "/posesynth_estimate";

// Sizes far below any budget: the chain's plumbing, not its accuracy.
const std::string kTinySizes =
    " --budget=fast --threads=1 --bundle_forest_tables=8"
    " --bundle_forest_features=20 --bundle_forest_object_px=50"
    " --bundle_forest_background_px=100 --bundle_cnn_train_tables=4"
    " --bundle_cnn_val_tables=4 --bundle_cnn_steps=4"
    " --bundle_cnn_validation_interval=2 --bundle_cnn_val_images=2"
    " --bundle_validation_tables=4 --bundle_num_hypotheses=20"
    " --bundle_inlier_num_refined=3 --bundle_preemptive_keep=10";

// A 80 x 60 x 40 mm box as OBJ; with a material, each face maps the whole
// texture image.
void WriteBox(const std::string& path, const std::string& material) {
  std::ofstream obj(path);
  if (!material.empty()) obj << "mtllib " << material << "\nusemtl m\n";
  for (int i = 0; i < 8; ++i) {
    obj << "v " << (i & 1 ? 40 : -40) << " " << (i & 2 ? 30 : -30) << " "
        << (i & 4 ? 20 : -20) << "\n";
  }
  obj << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  const int faces[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5},
                           {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (const auto& face : faces) {
    obj << "f";
    for (int k = 0; k < 4; ++k) obj << " " << face[k] << "/" << k + 1;
    obj << "\n";
  }
}

class TrainModelsAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    *dir_ = testing::ProcessTestDir("train_models_app_test");
    fs::create_directories(*dir_ + "/meshes");
    const std::string meshes = *dir_ + "/meshes/";
    WriteBox(meshes + "grey_box.obj", "");
    // The LINEMOD phone (data/lm_extra): a scan of 66k triangles.
    fs::copy_file(POSESYNTH_SOURCE_DIR "/data/lm_extra/models/obj_000015.ply",
                  meshes + "phone.ply");
    cv::Mat texture(32, 32, CV_8UC3, cv::Scalar(0, 0, 220));
    texture.rowRange(0, 16).setTo(cv::Scalar(0, 200, 0));
    cv::imwrite(meshes + "box_texture.png", texture);
    std::ofstream(meshes + "textured_box.mtl")
        << "newmtl m\nKd 1 1 1\nmap_Kd box_texture.png\n";
    WriteBox(meshes + "textured_box.obj", "textured_box.mtl");
    *status_ = testing::RunProgram(kTrain, TrainFlags(*dir_ + "/bundle"),
                                   *dir_ + "/train.log");
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  static std::string TrainFlags(const std::string& output) {
    return "--models=" + *dir_ + "/meshes --output=" + output + kTinySizes;
  }
  static std::string Bundle() { return *dir_ + "/bundle"; }
  static std::string ValidationData() {
    return Bundle() + "/.work/validation_data";
  }

  static inline std::string* dir_ = new std::string;
  static inline int* status_ = new int(-1);
};

TEST_F(TrainModelsAppTest, BuildsABundleAndEstimatesFromIt) {
  ASSERT_EQ(*status_, 0) << ReadText(*dir_ + "/train.log");
  const ModelBundle bundle = ModelBundle::Load(Bundle());
  ASSERT_EQ(bundle.ObjectIds(), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(bundle.manifest().objects[0].name, "grey_box");
  EXPECT_EQ(bundle.manifest().objects[1].name, "phone");
  EXPECT_EQ(bundle.manifest().objects[2].name, "textured_box");
  EXPECT_NEAR(bundle.manifest().objects[0].diameter_mm,
              std::sqrt(80.0 * 80 + 60 * 60 + 40 * 40), 1e-3);
  EXPECT_GT(bundle.manifest().objects[1].diameter_mm, 100.0);
  // The colours each mesh gave, and the scan decimated for rendering only.
  const BopDataset models(Bundle());
  EXPECT_TRUE(models.LoadModel(1).mesh.colors.empty());
  EXPECT_FALSE(models.LoadModel(2).mesh.colors.empty());
  const Mesh textured = models.LoadModel(3).mesh;
  ASSERT_FALSE(textured.colors.empty());
  int red = 0, green = 0;
  for (const Eigen::Vector3f& c : textured.colors) {
    red += c.x() > 0.7f && c.y() < 0.2f;
    green += c.y() > 0.6f && c.x() < 0.2f;
  }
  EXPECT_GT(red, 100);
  EXPECT_GT(green, 100);
  EXPECT_LE(models.LoadModel(2).mesh.num_triangles(), 50000);
  EXPECT_EQ(models.LoadEvalModel(2).mesh.num_triangles(), 66228);
  const std::string report = ReadText(Bundle() + "/report.md");
  EXPECT_NE(report.find("| grey_box | "), std::string::npos) << report;
  EXPECT_NE(report.find("| none |"), std::string::npos) << report;
  EXPECT_NE(report.find("texture " + *dir_ + "/meshes/box_texture.png"),
            std::string::npos)
      << report;
  EXPECT_EQ(bundle.manifest().budget, "fast");
  // The search it estimates with: the budget's, preemptive scoring as asked
  // with Brachmann's energy and none with the CNN's.
  const PoseEstimatorConfig search = bundle.EstimatorConfig();
  EXPECT_EQ(search.hypotheses.num_hypotheses, 20);
  EXPECT_EQ(search.hypotheses.preemptive.keep,
            bundle.EnergyName() == "brachmann" ? 10 : 0);
  EXPECT_EQ(search.refinement.inlier_max_triangles, 5000);
  EXPECT_FALSE(bundle.manifest().commit.empty());
  for (const std::string name : {"brachmann", "cnn", "cnn_initial"}) {
    EXPECT_EQ(bundle.manifest().validation_percent.count(name), 1u) << name;
  }
  EXPECT_EQ(bundle.manifest().validation_instances, 12);
  EXPECT_EQ(bundle.manifest().stages.size(), 15u);
  for (const StageRecord& stage : bundle.manifest().stages) {
    EXPECT_FALSE(stage.command.empty()) << stage.name;
    EXPECT_GT(stage.peak_rss_mb, 0.0) << stage.name;
  }
  EXPECT_EQ(bundle.CnnWeightPaths().size(), 1u);
  EXPECT_TRUE(fs::is_regular_file(Bundle() + "/report.md"));
  EXPECT_TRUE(fs::is_regular_file(Bundle() + "/accuracy_vs_occlusion.png"));
  EXPECT_TRUE(fs::is_regular_file(Bundle() + "/models_eval/obj_000003.ply"));

  // Nothing but the bundle, the data and the output.
  const std::string results = *dir_ + "/results.csv";
  ASSERT_EQ(testing::RunProgram(kEstimate,
                                "--bundle=" + Bundle() +
                                    " --dataset=" + ValidationData() +
                                    " --split=val --output=" + results,
                                *dir_ + "/estimate.log"),
            0)
      << ReadText(*dir_ + "/estimate.log");
  const std::vector<PoseEstimate> estimates = ReadBopResults(results);
  ASSERT_EQ(estimates.size(), 12u);  // 4 tables, each of the 3 objects
  std::map<int, int> per_object;
  for (const PoseEstimate& estimate : estimates) {
    ++per_object[estimate.obj_id];
    EXPECT_TRUE(estimate.pose.translation_mm().allFinite());
  }
  EXPECT_EQ(per_object, (std::map<int, int>{{1, 4}, {2, 4}, {3, 4}}));
  const std::string log = ReadText(*dir_ + "/estimate.log");
  EXPECT_NE(log.find("--num_hypotheses=20"), std::string::npos);
  EXPECT_NE(log.find("--forest=" + Bundle() + "/forest.bin"),
            std::string::npos);
}

TEST_F(TrainModelsAppTest, FlagsGivenOverrideTheBundle) {
  ASSERT_EQ(*status_, 0);
  ASSERT_EQ(testing::RunProgram(
                kEstimate,
                "--bundle=" + Bundle() + " --dataset=" + ValidationData() +
                    " --split=val --num_hypotheses=7 --max_frames=1 "
                    "--output=" +
                    *dir_ + "/override.csv",
                *dir_ + "/override.log"),
            0);
  const std::string log = ReadText(*dir_ + "/override.log");
  EXPECT_NE(log.find("--num_hypotheses=7"), std::string::npos);
  EXPECT_EQ(log.find("--num_hypotheses=20"), std::string::npos);
}

TEST_F(TrainModelsAppTest, EstimatesADatasetWithoutModelsOfItsOwn) {
  ASSERT_EQ(*status_, 0);
  const std::string data = *dir_ + "/frames_only";
  fs::copy(ValidationData(), data, fs::copy_options::recursive);
  fs::remove_all(data + "/models");
  fs::remove_all(data + "/models_eval");
  const std::string log = *dir_ + "/frames_only.log";
  ASSERT_EQ(testing::RunProgram(kEstimate,
                                "--bundle=" + Bundle() + " --dataset=" + data +
                                    " --split=val --max_frames=1 --output=" +
                                    *dir_ + "/frames_only.csv",
                                log),
            0)
      << ReadText(log);
  EXPECT_EQ(ReadBopResults(*dir_ + "/frames_only.csv").size(), 3u);
  EXPECT_NE(ReadText(log).find("missing: no accuracy to report"),
            std::string::npos);
}

TEST_F(TrainModelsAppTest, KilledRunResumesAndReusesFinishedStages) {
  const std::string output = *dir_ + "/killed";
  const std::string flags = TrainFlags(output) + " --objects=1";
  const pid_t pid =
      testing::StartProgram(kTrain, flags, *dir_ + "/killed_1.log");
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!fs::exists(output + "/.stages/train_forest.json") &&
         testing::ProgramRuns(pid) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(fs::exists(output + "/.stages/train_forest.json"))
      << ReadText(*dir_ + "/killed_1.log");
  const bool killed = testing::KillProgram(pid);
  ASSERT_EQ(testing::RunProgram(kTrain, flags, *dir_ + "/killed_2.log"), 0)
      << ReadText(*dir_ + "/killed_2.log");
  const std::string log = ReadText(*dir_ + "/killed_2.log");
  EXPECT_NE(log.find("resuming the unfinished run"), std::string::npos);
  EXPECT_NE(log.find("train_forest: done before, reused"), std::string::npos);
  EXPECT_NE(log.find("generate_forest_tables: done before, reused"),
            std::string::npos);
  if (!killed) GTEST_LOG_(INFO) << "the first run had finished before the kill";
  const ModelBundle resumed = ModelBundle::Load(output);
  // The stages of the first run keep their records: the import's time.
  ASSERT_FALSE(resumed.manifest().stages.empty());
  EXPECT_EQ(resumed.manifest().stages[0].name, "import_models");
  EXPECT_GT(resumed.manifest().stages[0].wall_s, 0.0);
  // Run again: refused, as the folder holds a bundle now.
  EXPECT_EQ(
      testing::RunProgram(kTrain, TrainFlags(output), *dir_ + "/killed_3.log"),
      1);
}

TEST_F(TrainModelsAppTest, BadInputsAreNamedAndExitWithOne) {
  ASSERT_EQ(*status_, 0);
  const std::string manifest_before = ReadText(Bundle() + "/bundle.json");
  // A minimal copy of the bundle to break, one file at a time.
  const auto copy = [](const std::string& name) {
    const std::string to = *dir_ + "/" + name;
    fs::create_directories(to);
    for (const std::string file :
         {"bundle.json", "bundle.flags", "forest.bin", "cnn.pscnn"}) {
      fs::copy_file(Bundle() + "/" + file, to + "/" + file);
    }
    fs::copy(Bundle() + "/models", to + "/models");
    return to;
  };
  const std::string no_forest = copy("no_forest");
  fs::remove(no_forest + "/forest.bin");
  const std::string newer = copy("newer");
  {
    std::string text = ReadText(newer + "/bundle.json");
    const std::string key = "\"format_version\": 1";
    text.replace(text.find(key), key.size(), "\"format_version\": 99");
    std::ofstream(newer + "/bundle.json") << text;
  }
  fs::create_directories(*dir_ + "/faceless");
  std::ofstream(*dir_ + "/faceless/points.obj")
      << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  fs::create_directories(*dir_ + "/other_run/.stages");
  std::ofstream(*dir_ + "/other_run/.stages/request.txt") << "models=x\n";
  fs::create_directories(*dir_ + "/other_files");
  std::ofstream(*dir_ + "/other_files/thesis.tex") << "mine";

  const std::string estimate_data = " --dataset=" + ValidationData() +
                                    " --split=val --output=" + *dir_ +
                                    "/bad.csv";
  const struct {
    std::string key, program, arguments, expected;
  } cases[] = {
      {"output_holds_a_bundle", kTrain, TrainFlags(Bundle()),
       Bundle() + " holds a bundle already"},
      {"output_holds_other_files", kTrain, TrainFlags(*dir_ + "/other_files"),
       "holds other files"},
      {"unfinished_run_of_other_settings", kTrain,
       TrainFlags(*dir_ + "/other_run"),
       "holds an unfinished run of other settings"},
      {"models_folder_missing", kTrain,
       "--models=" + *dir_ + "/absent --output=" + *dir_ + "/o1",
       *dir_ + "/absent: no such models folder"},
      {"mesh_without_faces", kTrain,
       "--models=" + *dir_ + "/faceless --output=" + *dir_ + "/o2",
       *dir_ + "/faceless/points.obj"},
      {"unknown_budget", kTrain,
       "--models=" + *dir_ + "/meshes --output=" + *dir_ + "/o3 --budget=huge",
       "budget_huge.flags"},
      {"bundle_missing_forest", kEstimate,
       "--bundle=" + no_forest + estimate_data,
       no_forest + "/forest.bin: the forest is missing"},
      {"bundle_newer_format", kEstimate, "--bundle=" + newer + estimate_data,
       "newer than this posesynth"},
      {"bundle_lacks_object", kEstimate,
       "--bundle=" + Bundle() + " --objects=5" + estimate_data,
       "the bundle has no object 5 (it has 1,2,3)"},
      {"not_a_bundle", kEstimate,
       "--bundle=" + *dir_ + "/meshes" + estimate_data,
       "is not a model bundle"},
  };
  for (const auto& c : cases) {
    const std::string log = *dir_ + "/" + c.key + ".log";
    EXPECT_EQ(testing::RunProgram(c.program, c.arguments, log), 1) << c.key;
    EXPECT_NE(ReadText(log).find(c.expected), std::string::npos)
        << c.key << ":\n"
        << ReadText(log);
    testing::RecordLoggedError(log, c.key);
  }
  EXPECT_EQ(ReadText(Bundle() + "/bundle.json"), manifest_before);
  EXPECT_EQ(ReadText(*dir_ + "/other_files/thesis.tex"), "mine");
  EXPECT_FALSE(fs::exists(*dir_ + "/bad.csv"));
}

}  // namespace
}  // namespace posesynth

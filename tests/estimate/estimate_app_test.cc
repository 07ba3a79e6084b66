// End-to-end: the posesynth_estimate program on the tiny dataset and forest
// of tiny_estimation_testing.h. It writes a BOP results CSV of rotations and
// translations, an overlay per frame, the same estimates however the frames
// are split into shards, and names a missing forest; each malformed input
// of BadInputsAreNamedAndExitWithOne ends it with exit code 1 and a message
// naming the file and the problem, and no results.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/eval/pose_errors.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_results.h"
#include "posesynth/io/image_io.h"
#include "tiny_estimation_testing.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_estimate";
constexpr int kObjId = testing::kTinyEstimationObjId;  // LM-O can

using testing::ReadText;

int RunApp(const std::string& arguments, const std::string& log) {
  return testing::RunProgram(kApp, arguments, log);
}

class EstimateAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The tiny data are shared and only read; outputs go to dir_.
    *data_ = testing::TinyEstimationData();
    *num_instances_ = testing::CountTestInstances(*data_ + "/dataset", kObjId);
    *dir_ = testing::ProcessTestDir("estimate_app_test");
    fs::create_directories(*dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  static std::string Flags() {
    return "--dataset=" + *data_ + "/dataset --forest=" + *data_ +
           "/forest.bin --split=test --energy=brachmann --num_hypotheses=64"
           " --refinement=inlier --inlier_num_refined=4 --seed=3";
  }

  static inline std::string* data_ = new std::string();
  static inline std::string* dir_ = new std::string();
  static inline int* num_instances_ = new int(0);
};

TEST_F(EstimateAppTest, WritesRigidPosesAndAnOverlayPerFrame) {
  ASSERT_EQ(*num_instances_, 2);  // 1 scene x 2 images, the object once each
  const std::string output = *dir_ + "/results.csv";
  const std::string overlays = *dir_ + "/overlays";
  const std::string log = *dir_ + "/log.txt";
  ASSERT_EQ(RunApp(Flags() + " --threads=2 --output=" + output +
                       " --overlays=" + overlays,
                   log),
            0)
      << ReadText(log);
  // The run says what it ran with.
  const std::string printed = ReadText(log);
  EXPECT_NE(printed.find("--seed=3"), std::string::npos) << printed;
  EXPECT_NE(printed.find("--forest=" + *data_ + "/forest.bin"),
            std::string::npos)
      << printed;

  // At most one estimate per instance, each a rigid motion in front of the
  // camera.
  const std::vector<PoseEstimate> estimates = ReadBopResults(output);
  ASSERT_GE(estimates.size(), 1u);
  ASSERT_LE(static_cast<int>(estimates.size()), *num_instances_);
  for (const PoseEstimate& e : estimates) {
    EXPECT_EQ(e.scene_id, 0);
    EXPECT_EQ(e.obj_id, kObjId);
    EXPECT_TRUE(std::isfinite(e.score));
    EXPECT_GE(e.time_s, 0.0);
    const Eigen::Matrix3d& r = e.pose.rotation();
    EXPECT_TRUE((r.transpose() * r).isIdentity(1e-6));
    EXPECT_NEAR(r.determinant(), 1.0, 1e-6);
    EXPECT_TRUE(e.pose.translation_mm().allFinite());
    EXPECT_GT(e.pose.translation_mm().z(), 0.0);
  }
  EXPECT_EQ(ReadText(output).rfind(kBopResultsHeader, 0), 0u)
      << "the CSV does not start with BOP's header";

  // One overlay per test frame, of the frame's size.
  for (const char* name : {"000000_000000.png", "000000_000001.png"}) {
    const cv::Mat overlay = cv::imread(overlays + "/" + name, cv::IMREAD_COLOR);
    ASSERT_FALSE(overlay.empty()) << name;
    EXPECT_EQ(overlay.size(), cv::Size(160, 120)) << name;
  }
}

// --energy=oracle scores the same hypotheses (same seed) by the truth's
// error: without refinement it chooses the hypothesis nearest the truth, so
// no estimate of another energy is nearer; the summary counts them.
TEST_F(EstimateAppTest, TheOracleChoosesTheHypothesisNearestTheTruth) {
  const std::string flags = Flags() + " --refinement=none --threads=1";
  const std::string log = *dir_ + "/oracle_log.txt";
  ASSERT_EQ(RunApp(flags + " --output=" + *dir_ + "/brachmann.csv", log), 0)
      << ReadText(log);
  ASSERT_EQ(
      RunApp(flags + " --energy=oracle --output=" + *dir_ + "/oracle.csv", log),
      0)
      << ReadText(log);
  EXPECT_NE(ReadText(log).find("all instances"), std::string::npos)
      << ReadText(log);
  const std::vector<PoseEstimate> brachmann =
      ReadBopResults(*dir_ + "/brachmann.csv");
  const std::vector<PoseEstimate> oracle =
      ReadBopResults(*dir_ + "/oracle.csv");
  ASSERT_EQ(oracle.size(), brachmann.size());
  ASSERT_FALSE(oracle.empty());
  const BopDataset dataset(*data_ + "/dataset");
  const PoseErrors errors(dataset.LoadEvalModel(kObjId));
  for (size_t k = 0; k < oracle.size(); ++k) {
    ASSERT_EQ(oracle[k].im_id, brachmann[k].im_id);
    const Pose truth =
        dataset.LoadFrame("test", 0, oracle[k].im_id).gt.at(0).pose;
    // The score is -E: minus the criterion error in diameters.
    const double oracle_error = errors.CriterionErrorMm(oracle[k].pose, truth);
    EXPECT_NEAR(-oracle[k].score, oracle_error / errors.diameter_mm(), 1e-6);
    EXPECT_LE(oracle_error,
              errors.CriterionErrorMm(brachmann[k].pose, truth) + 1e-6);
  }
}

// --energy=consensus scores by the unexplained share C in [0, 1];
// --consensus_weight=w by E_B + w C, so on the same hypotheses (same seed)
// its lowest energy lies above E_B's own (C > 0 wherever depth is noisy).
TEST_F(EstimateAppTest, TheConsensusScoresAloneAndAddedToTheEnergy) {
  const std::string flags = Flags() + " --refinement=none --threads=1";
  const std::string log = *dir_ + "/consensus_log.txt";
  const auto run = [&](const std::string& more, const std::string& name) {
    EXPECT_EQ(RunApp(flags + more + " --output=" + *dir_ + "/" + name, log), 0)
        << ReadText(log);
    return ReadBopResults(*dir_ + "/" + name);
  };
  const std::vector<PoseEstimate> brachmann = run("", "b.csv");
  const std::vector<PoseEstimate> consensus =
      run(" --energy=consensus", "c.csv");
  const std::vector<PoseEstimate> both = run(" --consensus_weight=2", "bc.csv");
  ASSERT_FALSE(brachmann.empty());
  ASSERT_EQ(consensus.size(), brachmann.size());
  ASSERT_EQ(both.size(), brachmann.size());
  for (size_t k = 0; k < brachmann.size(); ++k) {
    EXPECT_GE(-consensus[k].score, 0.0);
    EXPECT_LE(-consensus[k].score, 1.0);
    EXPECT_GT(-both[k].score, -brachmann[k].score);
  }
  EXPECT_NE(ReadText(log).find("--consensus_weight=2"), std::string::npos);
}

TEST_F(EstimateAppTest, ShardsConcatenateToTheSingleRun) {
  // Frame k draws from Rng(seed).Fork(k), whatever the shard and thread.
  const std::string log = *dir_ + "/shard_log.txt";
  ASSERT_EQ(
      RunApp(Flags() + " --threads=1 --output=" + *dir_ + "/all.csv", log), 0)
      << ReadText(log);
  std::vector<PoseEstimate> sharded;
  for (int shard = 0; shard < 2; ++shard) {
    const std::string path = *dir_ + "/shard" + std::to_string(shard) + ".csv";
    ASSERT_EQ(RunApp(Flags() + " --threads=2 --num_shards=2 --shard=" +
                         std::to_string(shard) + " --output=" + path,
                     log),
              0)
        << ReadText(log);
    for (const PoseEstimate& e : ReadBopResults(path)) sharded.push_back(e);
  }
  const std::vector<PoseEstimate> all = ReadBopResults(*dir_ + "/all.csv");
  ASSERT_EQ(sharded.size(), all.size());
  ASSERT_GE(all.size(), 1u);
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(sharded[i].im_id, all[i].im_id) << "estimate " << i;
    EXPECT_EQ(sharded[i].obj_id, all[i].obj_id) << "estimate " << i;
    EXPECT_EQ(sharded[i].score, all[i].score) << "estimate " << i;
    EXPECT_EQ(sharded[i].pose.rotation(), all[i].pose.rotation())
        << "estimate " << i;
    EXPECT_EQ(sharded[i].pose.translation_mm(), all[i].pose.translation_mm())
        << "estimate " << i;
  }
}

TEST_F(EstimateAppTest, MissingForestIsNamedAndExitsWithOne) {
  const std::string missing = *dir_ + "/no_such_forest.bin";
  const std::string log = *dir_ + "/missing_log.txt";
  EXPECT_EQ(RunApp("--dataset=" + *data_ + "/dataset --forest=" + missing +
                       " --output=" + *dir_ + "/unused.csv",
                   log),
            1);
  EXPECT_NE(ReadText(log).find(missing), std::string::npos) << ReadText(log);
}

TEST_F(EstimateAppTest, AnObjectIdThatIsNotAnIntegerIsNamedAndExitsWithOne) {
  // "5x" is refused like "x5" (one id parser for every program).
  for (const std::string ids : {"1,5x", "x5"}) {
    const std::string log = *dir_ + "/ids_log.txt";
    EXPECT_EQ(RunApp(Flags() + " --objects=" + ids + " --output=" + *dir_ +
                         "/unused.csv",
                     log),
              1)
        << ids;
    const std::string text = ReadText(log);
    EXPECT_NE(text.find("--objects: '" + ids.substr(ids.find(',') + 1) +
                        "' is not an integer id"),
              std::string::npos)
        << text;
  }
}

// --cnn_precision takes fp32 or bf16, and bf16 only where this machine
// runs it (EnergyNetwork::BFloat16Supported); a refused value is named and
// no results are written.
TEST_F(EstimateAppTest, CnnPrecisionIsCheckedAndNamed) {
  const std::string log = *dir_ + "/precision_log.txt";
  const std::string output = *dir_ + "/precision.csv";
  const std::string cnn = " --energy=cnn --cnn_weights=" POSESYNTH_SOURCE_DIR
                          "/models/cnn_demo_lmo.pscnn --max_frames=1"
                          " --output=" +
                          output;
  EXPECT_EQ(RunApp(Flags() + cnn + " --cnn_precision=fp16", log), 1);
  EXPECT_NE(
      ReadText(log).find("--cnn_precision must be fp32 or bf16, not 'fp16'"),
      std::string::npos)
      << ReadText(log);
  EXPECT_FALSE(fs::exists(output));

  const int bf16 = RunApp(Flags() + cnn + " --cnn_precision=bf16", log);
  if (EnergyNetwork::BFloat16Supported()) {
    EXPECT_EQ(bf16, 0) << ReadText(log);
    EXPECT_TRUE(fs::exists(output));
  } else {
    EXPECT_EQ(bf16, 1);
    EXPECT_NE(ReadText(log).find("--cnn_precision=bf16 needs a CPU with "
                                 "AVX512-BF16"),
              std::string::npos)
        << ReadText(log);
    EXPECT_FALSE(fs::exists(output));
  }
}

// Replaces the first match of the regular expression from in the file at
// path with to.
void EditFile(const std::string& path, const std::string& from,
              const std::string& to) {
  const std::string text = ReadText(path);
  const std::string edited = std::regex_replace(
      text, std::regex(from), to, std::regex_constants::format_first_only);
  ASSERT_NE(edited, text) << from << " not in " << path;
  std::ofstream(path, std::ios::trunc) << edited;
}

// The first share of the file at path, in its place.
void Truncate(const std::string& path, double share) {
  const std::string text = ReadText(path);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      << text.substr(0, static_cast<size_t>(share * text.size()));
}

TEST_F(EstimateAppTest, BadInputsAreNamedAndExitWithOne) {
  struct BadInput {
    std::string name;
    // Spoils the copy of the dataset (root) and the forest (forest).
    std::function<void(const std::string& root, const std::string& forest)>
        spoil;
    std::string flags;    // added to Flags()
    std::string message;  // after "posesynth_estimate: "; <root> replaced
  };
  const std::string scene = "/test/000000";
  const std::vector<BadInput> cases = {
      {"depth_8_bit",
       [&](const std::string& root, const std::string&) {
         cv::imwrite(root + scene + "/depth/000000.png",
                     cv::Mat(120, 160, CV_8UC1, cv::Scalar(9)));
       },
       "",
       "<root>" + scene +
           "/depth/000000.png: depth image has 1 channel(s) of "
           "8-bit, expected 1 channel of 16-bit"},
      {"depth_of_another_size",
       [&](const std::string& root, const std::string&) {
         cv::imwrite(root + scene + "/depth/000000.png",
                     cv::Mat(60, 80, CV_16UC1, cv::Scalar(9000)));
       },
       "",
       "<root>" + scene + "/rgb/000000.png is 160x120 but <root>" + scene +
           "/depth/000000.png is 80x60"},
      {"rgb_truncated",
       [&](const std::string& root, const std::string&) {
         Truncate(root + scene + "/rgb/000000.png", 0.5);
       },
       "", "<root>" + scene + "/rgb/000000.png: colour image unreadable"},
      {"depth_scale_zero",
       [&](const std::string& root, const std::string&) {
         EditFile(root + scene + "/scene_camera.json",
                  "\"depth_scale\":[0-9.e-]+", "\"depth_scale\":0");
       },
       "", "<root>" + scene + "/scene_camera.json: image 0: 'depth_scale'"},
      {"camera_fx_zero",
       [&](const std::string& root, const std::string&) {
         EditFile(root + scene + "/scene_camera.json", "\"cam_K\":\\[[^,]*,",
                  "\"cam_K\":[0,");
       },
       "", "<root>" + scene + "/scene_camera.json: image 0"},
      {"rotation_that_is_not_one",
       [&](const std::string& root, const std::string&) {
         EditFile(root + scene + "/scene_gt.json", "\"cam_R_m2c\":\\[[^,]*,",
                  "\"cam_R_m2c\":[2,");
       },
       "", "<root>" + scene + "/scene_gt.json: image 0, instance 0"},
      {"scene_without_camera_file",
       [&](const std::string& root, const std::string&) {
         fs::remove(root + scene + "/scene_camera.json");
       },
       "", "<root>" + scene + "/scene_camera.json: file missing"},
      {"empty_model",
       [&](const std::string& root, const std::string&) {
         std::ofstream(root + "/models/obj_000005.ply", std::ios::trunc);
       },
       "", "<root>/models/obj_000005.ply"},
      {"missing_model",
       [&](const std::string& root, const std::string&) {
         fs::remove(root + "/models/obj_000005.ply");
       },
       "", "<root>/models/obj_000005.ply: mesh file missing"},
      {"empty_split",
       [&](const std::string& root, const std::string&) {
         fs::remove_all(root + "/test");
         fs::create_directories(root + "/test");
       },
       "", "<root>/test: split directory holds no scene"},
      {"truncated_forest",
       [&](const std::string&, const std::string& forest) {
         Truncate(forest, 0.5);
       },
       "", "<forest>: forest file is truncated"},
      {"object_the_dataset_does_not_know", nullptr, " --objects=1",
       "<root>/models/models_info.json: object 1 missing"},
      // Object 1 added to the dataset (a copy of 5), not to the forest:
      // refused before any frame, naming the forest file.
      {"object_the_forest_does_not_know",
       [&](const std::string& root, const std::string&) {
         EditFile(root + "/models/models_info.json",
                  "\"5\"(\\s*:\\s*\\{[^}]*\\})", "\"1\"$1, \"5\"$1");
         fs::copy_file(root + "/models/obj_000005.ply",
                       root + "/models/obj_000001.ply");
       },
       " --objects=1", "<forest>: the forest was not trained for object 1"},
      {"unknown_ceres_axis", nullptr,
       " --refinement=inlier+ceres --ceres_fixed_axes=tz,depth",
       "--ceres_fixed_axes: tangent axis 'depth' is not one of rx, ry, rz, "
       "tx, ty, tz"},
      {"negative_consensus_weight", nullptr, " --consensus_weight=-1",
       "--consensus_weight must be a finite number >= 0"},
      {"consensus_stride_zero", nullptr,
       " --consensus_weight=1 --consensus_stride_px=0",
       "--consensus_weight must be a finite number >= 0, "
       "--consensus_inlier_mm > 0 and --consensus_stride_px >= 1"},
      {"oracle_with_consensus", nullptr,
       " --energy=oracle --consensus_weight=1",
       "--energy=oracle takes no --consensus_weight"},
      {"truncated_cnn_weights",
       [&](const std::string& root, const std::string&) {
         std::ofstream(root + "/weights.pscnn") << "PSCNNWTS";
       },
       " --energy=cnn --cnn_weights=<root>/weights.pscnn",
       "<root>/weights.pscnn: truncated weights"},
  };
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string root = *dir_ + "/bad_" + c.name;
    const std::string forest = root + "/forest.bin";
    fs::remove_all(root);
    fs::copy(*data_ + "/dataset", root, fs::copy_options::recursive);
    fs::copy_file(*data_ + "/forest.bin", forest);
    if (c.spoil) c.spoil(root, forest);
    const auto place = [&](std::string text) {
      for (const auto& [key, value] :
           {std::pair<std::string, std::string>{"<root>", root},
            {"<forest>", forest}}) {
        for (size_t at; (at = text.find(key)) != std::string::npos;)
          text.replace(at, key.size(), value);
      }
      return text;
    };
    const std::string output = root + "/results.csv";
    const std::string log = root + "/log.txt";
    EXPECT_EQ(RunApp(Flags() + " --dataset=" + root + " --forest=" + forest +
                         place(c.flags) + " --output=" + output,
                     log),
              1)
        << ReadText(log);
    testing::RecordLoggedError(log, "error_message_" + c.name);
    EXPECT_NE(ReadText(log).find("posesynth_estimate: " + place(c.message)),
              std::string::npos)
        << ReadText(log);
    EXPECT_FALSE(fs::exists(output));
  }
}

// Frames without an annotated instance of the objects (e.g. one shard of a
// split) are no error: the results hold no row and no accuracy is printed.
TEST_F(EstimateAppTest, FramesWithoutInstancesOfTheObjectsGiveNoRows) {
  const std::string root = *dir_ + "/no_instances";
  fs::remove_all(root);
  fs::copy(*data_ + "/dataset", root, fs::copy_options::recursive);
  for (int image = 0; image < *num_instances_; ++image) {  // one each
    EditFile(root + "/test/000000/scene_gt.json", "\"obj_id\":\\s*5",
             "\"obj_id\": 1");
  }
  const std::string output = root + "/results.csv";
  const std::string log = root + "/log.txt";
  ASSERT_EQ(RunApp(Flags() + " --dataset=" + root + " --output=" + output, log),
            0)
      << ReadText(log);
  EXPECT_TRUE(ReadBopResults(output).empty());
  EXPECT_NE(ReadText(log).find("no annotated instance of the objects"),
            std::string::npos)
      << ReadText(log);
  EXPECT_EQ(ReadText(log).find("all instances"), std::string::npos);
}

}  // namespace
}  // namespace posesynth

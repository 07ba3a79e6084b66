// ModelBundle: a complete bundle loads with its files made absolute and its
// settings mapped onto the estimator; each incomplete or newer bundle is
// refused with the file named.

#include "posesynth/bundle/model_bundle.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

class ModelBundleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = (fs::temp_directory_path() /
             ("model_bundle_test_" + std::to_string(getpid())))
                .string();
    fs::remove_all(root_);
    fs::create_directories(root_ + "/models");
    std::ofstream(root_ + "/forest.bin") << "f";
    std::ofstream(root_ + "/cnn.pscnn") << "w";
    std::ofstream(root_ + "/models/models_info.json") << "{}";
    std::ofstream(root_ + "/models/obj_000003.ply") << "ply";
    std::ofstream(root_ + "/bundle.flags")
        << "# comment\n--forest=forest.bin\n--cnn_weights=cnn.pscnn\n"
           "--energy=cnn\n--num_hypotheses=77\n--preemptive_keep=40\n"
           "--inlier_threshold_mm=12.5\n--brachmann_depth_threshold_mm=33\n"
           "--consensus_weight=4\n";
    manifest_.objects = {{3, "mug", 120.0}};
    manifest_.forest_file = "forest.bin";
    manifest_.cnn_weight_files = {"cnn.pscnn"};
    manifest_.validation_percent = {{"brachmann", 50.0}, {"cnn", 55.5}};
    manifest_.validation_instances = 40;
    manifest_.stages = {
        {"train_forest", "posesynth_train_forest --x", 12.5, 300.0}};
    WriteBundleManifest(root_ + "/bundle.json", manifest_);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string LoadError() {
    try {
      ModelBundle::Load(root_);
    } catch (const Error& error) {
      return error.what();
    }
    return "";
  }

  std::string root_;
  BundleManifest manifest_;
};

TEST_F(ModelBundleTest, LoadsFilesSettingsAndManifest) {
  const ModelBundle bundle = ModelBundle::Load(root_);
  EXPECT_EQ(bundle.ForestPath(), root_ + "/forest.bin");
  ASSERT_EQ(bundle.CnnWeightPaths().size(), 1u);
  EXPECT_EQ(bundle.Setting("cnn_weights", ""), root_ + "/cnn.pscnn");
  EXPECT_EQ(bundle.Setting("forest", ""), root_ + "/forest.bin");
  EXPECT_EQ(bundle.EnergyName(), "cnn");
  EXPECT_EQ(bundle.ObjectIds(), std::vector<int>{3});
  EXPECT_EQ(bundle.manifest().objects[0].name, "mug");
  EXPECT_DOUBLE_EQ(bundle.manifest().validation_percent.at("cnn"), 55.5);
  EXPECT_EQ(bundle.manifest().validation_instances, 40);
  ASSERT_EQ(bundle.manifest().stages.size(), 1u);
  EXPECT_DOUBLE_EQ(bundle.manifest().stages[0].peak_rss_mb, 300.0);
  const PoseEstimatorConfig estimator = bundle.EstimatorConfig();
  EXPECT_EQ(estimator.hypotheses.num_hypotheses, 77);
  EXPECT_EQ(estimator.hypotheses.preemptive.keep, 40);
  EXPECT_DOUBLE_EQ(estimator.refinement.inlier_threshold_mm, 12.5);
  // Left out of the flagfile: the library's default.
  EXPECT_EQ(estimator.refinement.inlier_num_refined,
            PoseEstimatorConfig().refinement.inlier_num_refined);
  EXPECT_EQ(std::count(estimator.refinement.ceres.fixed_axes.begin(),
                       estimator.refinement.ceres.fixed_axes.end(), true),
            0);
  const EnergyFactoryConfig energy = bundle.EnergyConfig();
  EXPECT_DOUBLE_EQ(energy.brachmann.depth_threshold_mm, 33.0);
  EXPECT_DOUBLE_EQ(energy.consensus_weight, 4.0);
  EXPECT_EQ(energy.consensus.stride_px, ConsensusEnergyConfig().stride_px);
  EXPECT_EQ(energy.cnn.weights_path, root_ + "/cnn.pscnn");
  EXPECT_NO_THROW(bundle.RequireObjects({3}));
}

TEST_F(ModelBundleTest, MissingFilesAreNamed) {
  for (const std::string file :
       {"forest.bin", "cnn.pscnn", "bundle.flags", "models/obj_000003.ply",
        "models/models_info.json"}) {
    SetUp();
    fs::remove(root_ + "/" + file);
    const std::string message = LoadError();
    EXPECT_NE(message.find(root_ + "/" + file), std::string::npos)
        << file << ": " << message;
    EXPECT_NE(message.find("missing"), std::string::npos) << message;
  }
  fs::remove(root_ + "/bundle.json");
  EXPECT_NE(LoadError().find("is not a model bundle"), std::string::npos);
  EXPECT_FALSE(ModelBundle::IsBundle(root_));
}

TEST_F(ModelBundleTest, NewerFormatIsRefused) {
  manifest_.format_version = kBundleFormatVersion + 1;
  WriteBundleManifest(root_ + "/bundle.json", manifest_);
  const std::string message = LoadError();
  EXPECT_NE(message.find("newer than this posesynth"), std::string::npos)
      << message;
  EXPECT_NE(message.find(root_ + "/bundle.json"), std::string::npos);
}

TEST_F(ModelBundleTest, CorruptManifestIsNamed) {
  std::ofstream(root_ + "/bundle.json") << "{\"format_version\": 1, ";
  EXPECT_NE(LoadError().find("not valid JSON"), std::string::npos);
}

TEST_F(ModelBundleTest, AnObjectItLacksIsNamed) {
  const ModelBundle bundle = ModelBundle::Load(root_);
  try {
    bundle.RequireObjects({3, 8});
    FAIL() << "object 8 accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("no object 8 (it has 3)"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(ModelBundleTest, NonNumericSettingIsNamed) {
  std::ofstream(root_ + "/bundle.flags", std::ios::app)
      << "--inlier_max_steps=many\n";
  const ModelBundle bundle = ModelBundle::Load(root_);
  EXPECT_THROW(bundle.EstimatorConfig(), Error);
}

TEST_F(ModelBundleTest, CeresFixedAxesAreReadAndAnUnknownOneIsNamed) {
  std::ofstream(root_ + "/bundle.flags", std::ios::app)
      << "--ceres_fixed_axes=tz\n";
  const TangentAxisMask tz = {false, false, false, false, false, true};
  EXPECT_EQ(
      ModelBundle::Load(root_).EstimatorConfig().refinement.ceres.fixed_axes,
      tz);
  std::ofstream(root_ + "/bundle.flags", std::ios::app)
      << "--ceres_fixed_axes=depth\n";
  try {
    ModelBundle::Load(root_).EstimatorConfig();
    FAIL() << "an unknown axis was accepted";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(root_ + "/bundle.flags: --ceres_fixed_axes"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("'depth'"), std::string::npos) << message;
  }
}

TEST_F(ModelBundleTest, AFlagfileLineWithoutAFlagIsNamedWithItsLine) {
  std::ofstream(root_ + "/bundle.flags", std::ios::app) << "  --=7\n";
  const std::string message = LoadError();
  EXPECT_NE(message.find(root_ + "/bundle.flags:10: '--=7' names no flag"),
            std::string::npos)
      << message;
}

TEST_F(ModelBundleTest, AFlagfileThatReadsAnotherIsRefused) {
  std::ofstream(root_ + "/elsewhere.flags") << "--num_hypotheses=5\n";
  std::ofstream(root_ + "/bundle.flags", std::ios::app)
      << "--flagfile=" << root_ << "/elsewhere.flags\n";
  const std::string message = LoadError();
  EXPECT_NE(message.find(root_ + "/bundle.flags:10: a bundle's flagfile may "
                                 "not read another"),
            std::string::npos)
      << message;
}

}  // namespace
}  // namespace posesynth

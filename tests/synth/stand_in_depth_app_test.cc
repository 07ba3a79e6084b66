// End-to-end: the posesynth_stand_in_depth program on the bundled LM-O
// frames (colour only). It writes a BOP dataset that reads back with the
// frames' colour and ground truth, a depth image per frame, visible masks,
// and the models;
// the same seed gives the same files; each bad input ends it with exit code
// 1 and a message naming the flag or file and the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_stand_in_depth";
const std::string kLmoRoot = POSESYNTH_SOURCE_DIR "/data/lmo";

using testing::ReadText;

class StandInDepthAppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ProcessTestDir("stand_in_depth_app_test") + "/" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  int Run(const std::string& arguments, const std::string& log) {
    return testing::RunProgram(kApp, arguments, log);
  }

  std::string dir_;
};

TEST_F(StandInDepthAppTest, WritesADatasetWithTheFramesAndADepthEach) {
  const std::string out = dir_ + "/out";
  const std::string log = dir_ + "/log.txt";
  ASSERT_EQ(Run("--dataset=" + kLmoRoot + " --output_dir=" + out, log), 0)
      << ReadText(log);
  EXPECT_NE(ReadText(log).find("posesynth_stand_in_depth: seed 1"),
            std::string::npos);
  const BopDataset source(kLmoRoot);
  const BopDataset written(out);
  EXPECT_TRUE(fs::exists(out + "/models/models_info.json"));
  ASSERT_EQ(written.SceneIds("test"), source.SceneIds("test"));
  int frames = 0;
  for (int scene_id : source.SceneIds("test")) {
    ASSERT_EQ(written.ImageIds("test", scene_id),
              source.ImageIds("test", scene_id));
    for (int im_id : source.ImageIds("test", scene_id)) {
      const Frame before = source.LoadFrame("test", scene_id, im_id);
      const Frame after = written.LoadFrame("test", scene_id, im_id);
      ASSERT_FALSE(after.depth_mm.empty()) << im_id;
      ASSERT_EQ(after.depth_mm.size(), before.rgb.size());
      EXPECT_EQ(cv::norm(after.rgb, before.rgb, cv::NORM_INF), 0.0) << im_id;
      ASSERT_EQ(after.gt.size(), before.gt.size());
      for (size_t k = 0; k < before.gt.size(); ++k) {
        EXPECT_EQ(after.gt[k].obj_id, before.gt[k].obj_id);
        EXPECT_LT((after.gt[k].pose.translation_mm() -
                   before.gt[k].pose.translation_mm())
                      .norm(),
                  1e-3);
      }
      ASSERT_EQ(after.gt_info.size(), before.gt_info.size());
      // A visible mask per annotation, disjoint; the stand-in hides an
      // object only behind the annotated objects, the plane and the wall,
      // so it shows at least about what the real frame shows (BOP's
      // px_count_visib, which the real clutter lowers).
      cv::Mat covered(after.rgb.size(), CV_8UC1, cv::Scalar(0));
      for (size_t k = 0; k < after.gt.size(); ++k) {
        const cv::Mat mask = written.LoadMaskVisib(
            "test", scene_id, im_id, static_cast<int>(k), after.rgb.size());
        const int visible_px = cv::countNonZero(mask);
        EXPECT_GE(visible_px, 0.8 * before.gt_info[k].px_count_visib)
            << "object " << after.gt[k].obj_id << " in image " << im_id;
        EXPECT_EQ(cv::countNonZero(mask & covered), 0)
            << "object " << after.gt[k].obj_id << " in image " << im_id;
        covered |= mask;
      }
      // The plane fills a fifth of the lowest view (image 499, about 10
      // degrees above the table) and more of the others; depths in the
      // Kinect's range, and every object's centre at about its own depth or
      // nearer (an occluder in front).
      const double measured =
          cv::countNonZero(after.depth_mm > 0) / double(after.depth_mm.total());
      EXPECT_GT(measured, 0.15) << im_id;
      double min_mm = 0.0, max_mm = 0.0;
      cv::minMaxLoc(after.depth_mm, &min_mm, &max_mm, nullptr, nullptr,
                    after.depth_mm > 0);
      EXPECT_GE(min_mm, 300.0);
      EXPECT_LE(max_mm, 4000.0);
      for (const GroundTruthInstance& truth : after.gt) {
        const Eigen::Vector2d uv =
            after.camera.Project(truth.pose.translation_mm());
        const float depth =
            after.depth_mm.at<float>(static_cast<int>(std::lround(uv.y())),
                                     static_cast<int>(std::lround(uv.x())));
        if (depth == 0.0f) continue;  // shadowed or dropped
        EXPECT_LT(depth, truth.pose.translation_mm().z() + 150.0)
            << "object " << truth.obj_id << " in image " << im_id;
      }
      ++frames;
    }
  }
  EXPECT_EQ(frames, 3);
}

TEST_F(StandInDepthAppTest, TheSeedDecidesTheFiles) {
  const std::string depth = "/test/000002/depth/000008.png";
  for (const char* run : {"a", "b"}) {
    ASSERT_EQ(Run("--dataset=" + kLmoRoot + " --output_dir=" + dir_ + "/" +
                      run + " --object_colors=rendered",
                  dir_ + "/log.txt"),
              0)
        << ReadText(dir_ + "/log.txt");
  }
  ASSERT_EQ(Run("--dataset=" + kLmoRoot + " --output_dir=" + dir_ +
                    "/c --object_colors=rendered --seed=2",
                dir_ + "/log.txt"),
            0);
  EXPECT_EQ(ReadText(dir_ + "/a" + depth), ReadText(dir_ + "/b" + depth));
  EXPECT_NE(ReadText(dir_ + "/a" + depth), ReadText(dir_ + "/c" + depth));
  const std::string rgb = "/test/000002/rgb/000008.png";
  EXPECT_EQ(ReadText(dir_ + "/a" + rgb), ReadText(dir_ + "/b" + rgb));
  EXPECT_NE(ReadText(dir_ + "/a" + rgb), ReadText(dir_ + "/c" + rgb));
}

// The shift moves the depth image against the colour, nothing else: with
// the same seed, column x of the shifted depth is column x - 4 of the
// unshifted one, and the first 4 columns have no depth.
TEST_F(StandInDepthAppTest, DepthShiftMovesTheDepthImageToTheRight) {
  for (const char* shift : {"0", "4"}) {
    ASSERT_EQ(Run("--dataset=" + kLmoRoot + " --output_dir=" + dir_ + "/" +
                      shift + " --depth_shift_px=" + shift,
                  dir_ + "/log.txt"),
              0)
        << ReadText(dir_ + "/log.txt");
  }
  const cv::Mat base = BopDataset(dir_ + "/0").LoadFrame("test", 2, 8).depth_mm;
  const cv::Mat shifted =
      BopDataset(dir_ + "/4").LoadFrame("test", 2, 8).depth_mm;
  ASSERT_EQ(base.size(), shifted.size());
  EXPECT_EQ(cv::countNonZero(shifted.colRange(0, 4)), 0);
  EXPECT_EQ(cv::norm(shifted.colRange(4, shifted.cols),
                     base.colRange(0, base.cols - 4), cv::NORM_INF),
            0.0);
  EXPECT_GT(cv::countNonZero(base), 0);
}

TEST_F(StandInDepthAppTest, AProjectorCoveringTheViewGivesTheLeftEdgeDepth) {
  for (const char* covers : {"false", "true"}) {
    ASSERT_EQ(Run("--dataset=" + kLmoRoot + " --output_dir=" + dir_ + "/" +
                      covers + " --synth_projector_covers_view=" + covers,
                  dir_ + "/log.txt"),
              0)
        << ReadText(dir_ + "/log.txt");
  }
  // Image 8 sees the plane and the wall at 0.9-2 m: a projector of the
  // camera's field of view misses the 20 leftmost columns (fx b / z >= 21
  // px up to 2 m); the Kinect's lights most of them.
  const cv::Mat narrow =
      BopDataset(dir_ + "/false").LoadFrame("test", 2, 8).depth_mm;
  const cv::Mat wide =
      BopDataset(dir_ + "/true").LoadFrame("test", 2, 8).depth_mm;
  const cv::Mat left_narrow = narrow.colRange(0, 20) > 0;
  const cv::Mat left_wide = wide.colRange(0, 20) > 0;
  EXPECT_EQ(cv::countNonZero(left_narrow), 0);
  EXPECT_GT(cv::countNonZero(left_wide), 0.9 * left_wide.total());
}

TEST_F(StandInDepthAppTest, FlatColoursAreOneGrey) {
  const std::string out = dir_ + "/out";
  ASSERT_EQ(Run("--dataset=" + kLmoRoot + " --output_dir=" + out +
                    " --object_colors=flat",
                dir_ + "/log.txt"),
            0);
  const Frame frame = BopDataset(out).LoadFrame("test", 2, 8);
  double min_value = 0.0, max_value = 0.0;
  cv::minMaxLoc(frame.rgb.reshape(1), &min_value, &max_value);
  EXPECT_EQ(min_value, 128.0);
  EXPECT_EQ(max_value, 128.0);
}

TEST_F(StandInDepthAppTest, BadInputsAreNamedAndExitWithOne) {
  std::ofstream(dir_ + "/a_file") << "not a directory\n";
  fs::create_directories(dir_ + "/models_only/models");
  fs::copy_file(kLmoRoot + "/models/models_info.json",
                dir_ + "/models_only/models/models_info.json");
  struct BadInput {
    std::string name, arguments, message;
  };
  const std::string lmo = " --dataset=" + kLmoRoot;
  const std::string out = " --output_dir=" + dir_ + "/out";
  const std::vector<BadInput> inputs = {
      {"no_dataset", out, "posesynth_stand_in_depth: --dataset is required"},
      {"no_output_dir", lmo,
       "posesynth_stand_in_depth: --output_dir is required"},
      {"missing_dataset", out + " --dataset=" + dir_ + "/no_such_dataset",
       "posesynth_stand_in_depth: " + dir_ +
           "/no_such_dataset: BOP dataset root is not a directory"},
      {"unknown_colours", lmo + out + " --object_colors=sepia",
       "posesynth_stand_in_depth: --object_colors must be real, rendered or "
       "flat, not 'sepia'"},
      {"plane_not_positive", lmo + out + " --plane_size_mm=0",
       "posesynth_stand_in_depth: --plane_size_mm must be positive"},
      {"wall_distance_negative", lmo + out + " --wall_distance_mm=-1",
       "posesynth_stand_in_depth: --wall_distance_mm must be 0 (no wall) or "
       "positive"},
      {"models_root_without_meshes",
       lmo + out + " --models=" + dir_ + "/models_only",
       "posesynth_stand_in_depth: " + dir_ +
           "/models_only/models/obj_000001.ply: mesh file missing"},
      {"output_under_a_file", lmo + " --output_dir=" + dir_ + "/a_file/out",
       "posesynth_stand_in_depth: " + dir_ +
           "/a_file/out/models: cannot copy " + kLmoRoot +
           "/models into it (Not a directory)"},
  };
  int n = 0;
  for (const BadInput& input : inputs) {
    const std::string log = dir_ + "/" + input.name + ".txt";
    EXPECT_EQ(Run(input.arguments, log), 1)
        << input.name << ": " << ReadText(log);
    testing::RecordLoggedError(log, "error_message_" + std::to_string(++n));
    EXPECT_NE(ReadText(log).find(input.message), std::string::npos)
        << input.name << ": " << ReadText(log);
  }
  EXPECT_FALSE(fs::exists(dir_ + "/out/test"));
}

}  // namespace
}  // namespace posesynth

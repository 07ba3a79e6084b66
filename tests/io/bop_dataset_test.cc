#include "posesynth/io/bop_dataset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "io_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/io/image_io.h"

namespace posesynth {
namespace {

const std::string kLmo = POSESYNTH_SOURCE_DIR "/data/lmo";

TEST(BopDatasetTest, BundledLmoFrame) {
  const BopDataset dataset(kLmo);
  EXPECT_EQ(dataset.SceneIds("test"), std::vector<int>({2}));
  EXPECT_EQ(dataset.ImageIds("test", 2), std::vector<int>({8, 499, 1071}));

  const Frame frame = dataset.LoadFrame("test", 2, 8);
  EXPECT_EQ(frame.scene_id, 2);
  EXPECT_EQ(frame.im_id, 8);
  EXPECT_EQ(frame.rgb.type(), CV_8UC3);
  EXPECT_EQ(frame.rgb.cols, 640);
  EXPECT_EQ(frame.rgb.rows, 480);
  EXPECT_TRUE(frame.depth_mm.empty());  // the bundled frames have no depth
  EXPECT_EQ(frame.camera.width(), 640);
  EXPECT_EQ(frame.camera.height(), 480);
  EXPECT_DOUBLE_EQ(frame.camera.fx(), 572.4114);
  EXPECT_DOUBLE_EQ(frame.camera.fy(), 573.57043);
  EXPECT_DOUBLE_EQ(frame.camera.cx(), 325.2611);
  EXPECT_DOUBLE_EQ(frame.camera.cy(), 242.04899);
  EXPECT_DOUBLE_EQ(frame.depth_scale, 1.0);

  std::vector<int> obj_ids;
  for (const GroundTruthInstance& instance : frame.gt) {
    obj_ids.push_back(instance.obj_id);
  }
  EXPECT_EQ(obj_ids, std::vector<int>({1, 5, 6, 8, 9, 10, 11, 12}));
  const Eigen::Vector3d t = frame.gt[0].pose.translation_mm();
  EXPECT_NEAR(t.x(), -24.87779034, 1e-9);
  EXPECT_NEAR(t.y(), -15.64017889, 1e-9);
  EXPECT_NEAR(t.z(), 1097.18626032, 1e-9);
  // The nearest rotation to the file's matrix (2.9e-4 from orthonormal).
  EXPECT_NEAR(frame.gt[0].pose.rotation()(0, 1), 0.43540977, 2.9e-4);

  ASSERT_EQ(frame.gt_info.size(), 8u);
  EXPECT_EQ(frame.gt_info[0].bbox_obj, (std::array<int, 4>{292, 218, 33, 39}));
  EXPECT_EQ(frame.gt_info[0].bbox_visib,
            (std::array<int, 4>{299, 218, 26, 39}));
  EXPECT_EQ(frame.gt_info[0].px_count_all, 1052);
  EXPECT_EQ(frame.gt_info[0].px_count_valid, 1028);
  EXPECT_EQ(frame.gt_info[0].px_count_visib, 718);
  EXPECT_DOUBLE_EQ(frame.gt_info[0].visib_fract, 0.6825095057034221);
}

TEST(BopDatasetTest, ModelsPreferModelsEvalForMetrics) {
  const BopDataset dataset(kLmo);
  EXPECT_EQ(dataset.ModelPath(1), kLmo + "/models/obj_000001.ply");
  EXPECT_EQ(dataset.EvalModelPath(1), kLmo + "/models_eval/obj_000001.ply");
  EXPECT_EQ(dataset.MaskVisibPath("test", 2, 1071, 3),
            kLmo + "/test/000002/mask_visib/001071_000003.png");
  EXPECT_EQ(dataset.models_info().size(), 8u);

  const ObjectModel model = dataset.LoadModel(1);
  EXPECT_EQ(model.obj_id, 1);
  EXPECT_EQ(model.mesh.vertices_mm.size(), 5841u);
  EXPECT_EQ(model.mesh.num_triangles(), 11678);
  EXPECT_DOUBLE_EQ(model.info.diameter_mm, 102.099);

  const ObjectModel eval_model = dataset.LoadEvalModel(1);
  // models_eval/obj_000001.ply's header: 2825 vertices, 5646 faces.
  EXPECT_EQ(eval_model.mesh.vertices_mm.size(), 2825u);
  EXPECT_EQ(eval_model.mesh.num_triangles(), 5646);
  EXPECT_DOUBLE_EQ(eval_model.info.diameter_mm, 102.099);

  EXPECT_THROW(dataset.LoadModel(2), Error);  // not an LM-O object
}

TEST(BopDatasetTest, ConcurrentLoadsShareOneCache) {
  const BopDataset dataset(kLmo);
  std::vector<Frame> frames(6);
  std::vector<std::thread> threads;
  const int im_ids[3] = {8, 499, 1071};
  for (int i = 0; i < 6; ++i) {
    threads.emplace_back([&, i] {
      frames[i] = dataset.LoadFrame("test", 2, im_ids[i % 3]);
      dataset.models_info();
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(frames[i].im_id, im_ids[i % 3]);
    EXPECT_EQ(frames[i].gt.size(), frames[i].gt_info.size());
    EXPECT_FALSE(frames[i].gt.empty());
  }
  const BopDataset copy = dataset;  // copies share the cache
  EXPECT_EQ(&copy.models_info(), &dataset.models_info());
}

TEST(BopDatasetTest, SizeFromCameraJsonWithoutImages) {
  const io_testing::TempDir dir("bop_dataset_camera");
  const std::string scene = dir.path() + "/test/000001";
  WriteSceneCameras(
      scene + "/scene_camera.json",
      {{3, CameraRecord{{500, 0, 320, 0, 500, 240, 0, 0, 1}, 0.1}}});
  io_testing::ExpectErrorContains(
      [&] { BopDataset(dir.path()).LoadFrame("test", 1, 3); },
      {"camera.json", "missing"});
  io_testing::WriteFile(dir.path() + "/camera.json",
                        R"({"width": 320, "height": 200})");
  const Frame frame = BopDataset(dir.path()).LoadFrame("test", 1, 3);
  EXPECT_EQ(frame.camera.width(), 320);
  EXPECT_EQ(frame.camera.height(), 200);
  EXPECT_DOUBLE_EQ(frame.depth_scale, 0.1);
  EXPECT_TRUE(frame.gt.empty());
  EXPECT_TRUE(frame.gt_info.empty());
}

TEST(BopDatasetTest, DepthAndColourMustAgreeInSize) {
  const io_testing::TempDir dir("bop_dataset_sizes");
  const std::string scene = dir.path() + "/test/000001";
  WriteSceneCameras(
      scene + "/scene_camera.json",
      {{0, CameraRecord{{500, 0, 32, 0, 500, 24, 0, 0, 1}, 0.5}}});
  WriteColorImage(scene + "/rgb/000000.png",
                  cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  WriteDepthImage(scene + "/depth/000000.png",
                  cv::Mat(48, 64, CV_32FC1, cv::Scalar(700.0f)), 0.5);
  const Frame frame = BopDataset(dir.path()).LoadFrame("test", 1, 0);
  EXPECT_EQ(frame.camera.width(), 64);
  EXPECT_EQ(frame.camera.height(), 48);
  ASSERT_EQ(frame.depth_mm.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(frame.depth_mm.at<float>(10, 10), 700.0f);

  WriteDepthImage(scene + "/depth/000000.png",
                  cv::Mat(40, 64, CV_32FC1, cv::Scalar(700.0f)), 0.5);
  io_testing::ExpectErrorContains(
      [&] { BopDataset(dir.path()).LoadFrame("test", 1, 0); },
      {"rgb/000000.png is 64x48", "depth/000000.png is 64x40"});
}

TEST(BopDatasetTest, InconsistentSceneFilesNameBothFiles) {
  const io_testing::TempDir dir("bop_dataset_inconsistent");
  const std::string scene = dir.path() + "/test/000001";
  WriteSceneCameras(
      scene + "/scene_camera.json",
      {{0, CameraRecord{{500, 0, 32, 0, 500, 24, 0, 0, 1}, 1.0}},
       {1, CameraRecord{{500, 0, 32, 0, 500, 24, 0, 0, 1}, 1.0}}});
  WriteSceneGroundTruth(scene + "/scene_gt.json", {{0, {}}});
  io_testing::ExpectErrorContains(
      [&] { BopDataset(dir.path()).ImageIds("test", 1); },
      {"scene_gt.json: image 1", "scene_camera.json"});

  WriteSceneGroundTruth(scene + "/scene_gt.json",
                        {{0, {GroundTruthInstance{3, Pose()}}}, {1, {}}});
  WriteSceneGroundTruthInfo(scene + "/scene_gt_info.json", {{0, {}}, {1, {}}});
  io_testing::ExpectErrorContains(
      [&] { BopDataset(dir.path()).LoadFrame("test", 1, 0); },
      {"scene_gt_info.json: image 0 has 0 instances", "scene_gt.json has 1"});

  io_testing::ExpectErrorContains([&] { BopDataset(dir.path() + "/nowhere"); },
                                  {"nowhere", "not a directory"});
  io_testing::ExpectErrorContains(
      [&] { BopDataset(dir.path()).LoadFrame("test", 7, 0); },
      {"000007", "scene directory missing"});
  io_testing::ExpectErrorContains(
      [&] { BopDataset(dir.path()).SceneIds("train"); },
      {"train", "split directory missing"});
}

TEST(BopDatasetTest, MaskOfAnotherSizeIsNamed) {
  const io_testing::TempDir dir("bop_dataset_mask");
  const BopDataset dataset(dir.path());
  const std::string mask = dataset.MaskVisibPath("test", 1, 0, 0);
  WriteMaskImage(mask, cv::Mat(24, 32, CV_8UC1, cv::Scalar(255)));
  EXPECT_EQ(dataset.LoadMaskVisib("test", 1, 0, 0, cv::Size(32, 24)).size(),
            cv::Size(32, 24));
  io_testing::ExpectErrorContains(
      [&] { dataset.LoadMaskVisib("test", 1, 0, 0, cv::Size(64, 48)); },
      {mask + " is 32x24 but the image is 64x48"});
  io_testing::ExpectErrorContains(
      [&] { dataset.LoadMaskVisib("test", 1, 0, 1, cv::Size(32, 24)); },
      {dataset.MaskVisibPath("test", 1, 0, 1), "missing"});
}

// A scene directory without scene_camera.json (what a generator killed
// before it wrote the scene's JSON files leaves) is refused, never read as a
// scene without ground truth.
TEST(BopDatasetTest, SceneWithoutItsCameraFileIsRefused) {
  const io_testing::TempDir dir("bop_dataset_half_scene");
  const std::string scene = dir.path() + "/test/000001";
  WriteSceneGroundTruth(scene + "/scene_gt.json",
                        {{0, {GroundTruthInstance{3, Pose()}}}});
  WriteColorImage(scene + "/rgb/000000.png",
                  cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 2, 3)));
  const BopDataset dataset(dir.path());
  EXPECT_EQ(dataset.SceneIds("test"), std::vector<int>{1});
  io_testing::ExpectErrorContains([&] { dataset.ImageIds("test", 1); },
                                  {scene + "/scene_camera.json: file missing"});
}

// An empty split (a directory without scene directories) is named, not
// handed on as zero frames to estimate or evaluate.
TEST(BopDatasetTest, SplitWithoutScenesIsRefused) {
  const io_testing::TempDir dir("bop_dataset_empty_split");
  std::filesystem::create_directories(dir.path() + "/test/rgb");
  io_testing::ExpectErrorContains(
      [&] { BopDataset(dir.path()).SceneIds("test"); },
      {dir.path() + "/test: split directory holds no scene"});
}

TEST(BopDatasetTest, EmptyModelFileIsNamed) {
  const io_testing::TempDir dir("bop_dataset_empty_model");
  io_testing::WriteFile(dir.path() + "/models/models_info.json",
                        R"({"3": {"diameter": 100, "min_x": 0, "min_y": 0,
                        "min_z": 0, "size_x": 1, "size_y": 1, "size_z": 1}})");
  const BopDataset dataset(dir.path());
  io_testing::ExpectErrorContains([&] { dataset.LoadModel(3); },
                                  {dataset.ModelPath(3), "missing"});
  io_testing::WriteFile(dataset.ModelPath(3), "");
  io_testing::ExpectErrorContains([&] { dataset.LoadModel(3); },
                                  {dataset.ModelPath(3)});
  io_testing::ExpectErrorContains([&] { dataset.LoadModel(4); },
                                  {"models_info.json", "object 4"});
}

}  // namespace
}  // namespace posesynth

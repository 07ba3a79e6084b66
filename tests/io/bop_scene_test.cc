#include "posesynth/io/bop_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "io_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

const std::string kScene = POSESYNTH_SOURCE_DIR "/data/lmo/test/000002";
const std::string kFixtures = POSESYNTH_TEST_DATA_DIR "/io";

TEST(BopSceneTest, ReadsBundledLmoSceneGroundTruth) {
  const SceneGroundTruth gt = ReadSceneGroundTruth(kScene + "/scene_gt.json");
  ASSERT_EQ(gt.size(), 3u);
  ASSERT_EQ(gt.count(8), 1u);
  EXPECT_EQ(gt.count(499), 1u);
  EXPECT_EQ(gt.count(1071), 1u);
  const std::vector<GroundTruthInstance>& image = gt.at(8);
  std::vector<int> obj_ids;
  for (const GroundTruthInstance& instance : image) {
    obj_ids.push_back(instance.obj_id);
  }
  EXPECT_EQ(obj_ids, std::vector<int>({1, 5, 6, 8, 9, 10, 11, 12}));
  const Pose& first = image[0].pose;
  EXPECT_NEAR(first.translation_mm().x(), -24.87779034, 1e-9);
  EXPECT_NEAR(first.translation_mm().y(), -15.64017889, 1e-9);
  EXPECT_NEAR(first.translation_mm().z(), 1097.18626032, 1e-9);
  const std::array<double, 9> file_rotation = {
      0.89556014,  0.43540977,  0.09319581, 0.43772791, -0.82255369,
      -0.36341162, -0.08157829, 0.36621224, -0.92709042};
  const std::array<double, 9> rotation = first.BopRotation();
  // The file's matrix is 2.9e-4 from orthonormal (|R^T R - I|, max entry);
  // the nearest rotation moves its entries by no more than that.
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(rotation[i], file_rotation[i], 2.9e-4);
    EXPECT_GT(std::abs(rotation[i] - file_rotation[i]), 0.0);
  }
  // Instance 3's matrix deviates from orthonormality by 1.9e-3 in the file;
  // it is read as the nearest rotation.
  const Eigen::Matrix3d& r3 = image[3].pose.rotation();
  EXPECT_LT((r3.transpose() * r3 - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r3.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(r3(0, 0), 0.46235101, 2e-3);
  EXPECT_NEAR(r3(2, 2), -0.94751563, 2e-3);
  const Pose& last = image[7].pose;
  EXPECT_EQ(last.translation_mm(), Eigen::Vector3d(-234.336, 232.439, 993.956));
  EXPECT_NEAR(last.rotation()(1, 0), 0.867429, 9.1e-5);  // 9.0e-5 off
  EXPECT_EQ(gt.at(499).size(), 8u);
  EXPECT_EQ(gt.at(1071).size(), 8u);
}

TEST(BopSceneTest, ReadsBundledLmoCamerasAndInfo) {
  const SceneCameras cameras = ReadSceneCameras(kScene + "/scene_camera.json");
  ASSERT_EQ(cameras.size(), 3u);
  const CameraRecord& camera = cameras.at(1071);
  EXPECT_DOUBLE_EQ(camera.cam_K[0], 572.4114);
  EXPECT_DOUBLE_EQ(camera.cam_K[2], 325.2611);
  EXPECT_DOUBLE_EQ(camera.cam_K[4], 573.57043);
  EXPECT_DOUBLE_EQ(camera.cam_K[5], 242.04899);
  EXPECT_DOUBLE_EQ(camera.cam_K[8], 1.0);
  EXPECT_DOUBLE_EQ(camera.depth_scale, 1.0);

  const SceneGroundTruthInfo info =
      ReadSceneGroundTruthInfo(kScene + "/scene_gt_info.json");
  ASSERT_EQ(info.at(8).size(), 8u);
  const InstanceInfo& first = info.at(8)[0];
  EXPECT_EQ(first.bbox_obj, (std::array<int, 4>{292, 218, 33, 39}));
  EXPECT_EQ(first.bbox_visib, (std::array<int, 4>{299, 218, 26, 39}));
  EXPECT_EQ(first.px_count_all, 1052);
  EXPECT_EQ(first.px_count_valid, 1028);
  EXPECT_EQ(first.px_count_visib, 718);
  EXPECT_DOUBLE_EQ(first.visib_fract, 0.6825095057034221);
  EXPECT_DOUBLE_EQ(info.at(8)[1].visib_fract, 0.8959843837144451);
}

TEST(BopSceneTest, WritersRoundTrip) {
  Rng rng(7);
  SceneGroundTruth gt;
  SceneCameras cameras;
  SceneGroundTruthInfo info;
  for (int im_id : {0, 9, 10, 1234}) {
    for (int i = 0; i < 3; ++i) {
      gt[im_id].push_back(
          {i + 1, Pose(RandomRotation(rng),
                       Eigen::Vector3d(0.1 * i, -20.25, 700.0 + im_id))});
      InstanceInfo instance;
      instance.bbox_obj = {i, 2 * i, 30, 40};
      instance.bbox_visib = {i + 1, 2 * i, 20, 40};
      instance.px_count_all = 1200 + i;
      instance.px_count_valid = 1100 + i;
      instance.px_count_visib = 900 + i;
      instance.visib_fract = 900.0 / (1200 + i);
      info[im_id].push_back(instance);
    }
    cameras[im_id] = {{572.4114, 0, 325.2611, 0, 573.57043, 242.04899, 0, 0, 1},
                      0.1 * (im_id + 1)};
  }
  gt[10].clear();  // an image without instances
  info[10].clear();

  const io_testing::TempDir dir("bop_scene_round_trip");
  const std::string scene = dir.path() + "/a/b";
  WriteSceneGroundTruth(scene + "/scene_gt.json", gt);
  WriteSceneCameras(scene + "/scene_camera.json", cameras);
  WriteSceneGroundTruthInfo(scene + "/scene_gt_info.json", info);

  const SceneGroundTruth gt_back =
      ReadSceneGroundTruth(scene + "/scene_gt.json");
  ASSERT_EQ(gt_back.size(), gt.size());
  for (const auto& [im_id, instances] : gt) {
    ASSERT_EQ(gt_back.at(im_id).size(), instances.size());
    for (size_t i = 0; i < instances.size(); ++i) {
      const GroundTruthInstance& back = gt_back.at(im_id)[i];
      EXPECT_EQ(back.obj_id, instances[i].obj_id);
      EXPECT_LT((back.pose.rotation() - instances[i].pose.rotation()).norm(),
                1e-12);
      EXPECT_EQ(back.pose.translation_mm(), instances[i].pose.translation_mm());
    }
  }
  const SceneCameras cameras_back =
      ReadSceneCameras(scene + "/scene_camera.json");
  ASSERT_EQ(cameras_back.size(), cameras.size());
  for (const auto& [im_id, camera] : cameras) {
    EXPECT_EQ(cameras_back.at(im_id).cam_K, camera.cam_K);
    EXPECT_EQ(cameras_back.at(im_id).depth_scale, camera.depth_scale);
  }
  const SceneGroundTruthInfo info_back =
      ReadSceneGroundTruthInfo(scene + "/scene_gt_info.json");
  ASSERT_EQ(info_back.size(), info.size());
  for (const auto& [im_id, instances] : info) {
    ASSERT_EQ(info_back.at(im_id).size(), instances.size());
    for (size_t i = 0; i < instances.size(); ++i) {
      const InstanceInfo& back = info_back.at(im_id)[i];
      EXPECT_EQ(back.bbox_obj, instances[i].bbox_obj);
      EXPECT_EQ(back.bbox_visib, instances[i].bbox_visib);
      EXPECT_EQ(back.px_count_all, instances[i].px_count_all);
      EXPECT_EQ(back.px_count_valid, instances[i].px_count_valid);
      EXPECT_EQ(back.px_count_visib, instances[i].px_count_visib);
      EXPECT_EQ(back.visib_fract, instances[i].visib_fract);
    }
  }
}

TEST(BopSceneTest, WrittenFilesUseBopKeysAndStringImageIds) {
  const io_testing::TempDir dir("bop_scene_keys");
  const std::string path = dir.path() + "/scene_gt.json";
  WriteSceneGroundTruth(path, {{12, {GroundTruthInstance{5, Pose()}}}});
  std::ifstream file(path);
  std::string text;
  for (char c; file.get(c);) {
    if (c != ' ' && c != '\n') text += c;
  }
  EXPECT_EQ(text,
            "{\"12\":[{\"cam_R_m2c\":[1.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,1.0],"
            "\"cam_t_m2c\":[0.0,0.0,0.0],\"obj_id\":5}]}");
}

struct Fixture {
  const char* file;
  std::vector<std::string> message_parts;
};

class SceneGroundTruthFixtureTest : public ::testing::TestWithParam<Fixture> {};

TEST_P(SceneGroundTruthFixtureTest, ErrorNamesFileImageAndKey) {
  const std::string path = kFixtures + "/" + GetParam().file;
  std::vector<std::string> parts = GetParam().message_parts;
  parts.push_back(path);
  io_testing::ExpectErrorContains([&] { ReadSceneGroundTruth(path); }, parts);
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, SceneGroundTruthFixtureTest,
    ::testing::Values(
        Fixture{"scene_gt_short_rotation.json",
                {"image 8, instance 2: 'cam_R_m2c' has 8 values, expected 9"}},
        Fixture{"scene_gt_missing_translation.json",
                {"image 8, instance 1: key 'cam_t_m2c' missing"}},
        Fixture{"scene_gt_nan_rotation.json", {"not valid JSON", "NaN"}},
        Fixture{"scene_gt_string_obj_id.json",
                {"image 8, instance 0: 'obj_id'", "expected a number"}},
        Fixture{"scene_gt_truncated.json", {"not valid JSON"}},
        Fixture{"scene_gt_empty.json", {"empty"}},
        Fixture{"no_such_scene_gt.json", {"missing"}}));

struct Malformed {
  const char* name;
  const char* content;
  std::vector<std::string> message_parts;
};

class SceneFilesMalformedTest : public ::testing::TestWithParam<Malformed> {};

// Each case is written as scene_gt.json, scene_camera.json or
// scene_gt_info.json depending on its name's prefix.
TEST_P(SceneFilesMalformedTest, ErrorNamesFileImageAndKey) {
  const Malformed& c = GetParam();
  const io_testing::TempDir dir(std::string("bop_scene_bad_") + c.name);
  const std::string name = c.name;
  const std::string path = dir.path() + "/" + name + ".json";
  io_testing::WriteFile(path, c.content);
  std::vector<std::string> parts = c.message_parts;
  parts.push_back(path);
  if (name.rfind("gt_info", 0) == 0) {
    io_testing::ExpectErrorContains([&] { ReadSceneGroundTruthInfo(path); },
                                    parts);
  } else if (name.rfind("camera", 0) == 0) {
    io_testing::ExpectErrorContains([&] { ReadSceneCameras(path); }, parts);
  } else {
    io_testing::ExpectErrorContains([&] { ReadSceneGroundTruth(path); }, parts);
  }
}

#define POSESYNTH_K "\"cam_K\": [500, 0, 320, 0, 500, 240, 0, 0, 1]"
#define POSESYNTH_R "\"cam_R_m2c\": [1, 0, 0, 0, 1, 0, 0, 0, 1]"
#define POSESYNTH_T "\"cam_t_m2c\": [0, 0, 100]"
#define POSESYNTH_BOXES \
  "\"bbox_obj\": [1, 2, 3, 4], \"bbox_visib\": [1, 2, 3, 4]"
#define POSESYNTH_COUNTS \
  "\"px_count_all\": 10, \"px_count_valid\": 9, \"px_count_visib\": 8"

INSTANTIATE_TEST_SUITE_P(
    Files, SceneFilesMalformedTest,
    ::testing::Values(
        Malformed{"gt_bad_image_id", "{\"eight\": []}", {"image id 'eight'"}},
        Malformed{"gt_not_array", "{\"8\": {}}", {"image 8", "array"}},
        Malformed{
            "gt_not_rotation",
            "{\"3\": [{\"cam_R_m2c\": [1, 0, 0, 0, 1, 0, 0, 0, "
            "-1], " POSESYNTH_T ", \"obj_id\": 1}]}",
            {"image 3, instance 0: 'cam_R_m2c' is not a rotation", "det = -1"}},
        Malformed{"gt_fractional_obj_id",
                  "{\"3\": [{" POSESYNTH_R ", " POSESYNTH_T
                  ", \"obj_id\": 1.5}]}",
                  {"image 3, instance 0", "'obj_id'", "expected an integer"}},
        Malformed{"gt_string_in_translation",
                  "{\"3\": [{" POSESYNTH_R
                  ", \"cam_t_m2c\": [0, \"0\", 1], \"obj_id\": 1}]}",
                  {"image 3, instance 0", "'cam_t_m2c'", "expected a number"}},
        Malformed{"gt_translation_beyond_double",
                  "{\"3\": [{" POSESYNTH_R
                  ", \"cam_t_m2c\": [0, 0, 65e480], \"obj_id\": 1}]}",
                  {"a number is beyond the range of a double", "65e480"}},
        Malformed{"camera_missing_depth_scale",
                  "{\"5\": {" POSESYNTH_K "}}",
                  {"image 5", "'depth_scale' missing"}},
        Malformed{"camera_short_k",
                  "{\"5\": {\"cam_K\": [500, 0, 320, 0, 500, 240], "
                  "\"depth_scale\": 1}}",
                  {"image 5", "'cam_K' has 6 values, expected 9"}},
        Malformed{"camera_zero_depth_scale",
                  "{\"5\": {" POSESYNTH_K ", \"depth_scale\": 0}}",
                  {"image 5", "'depth_scale'", "expected > 0"}},
        Malformed{"camera_null_k",
                  "{\"5\": {\"cam_K\": null, \"depth_scale\": 1}}",
                  {"image 5", "'cam_K' is null"}},
        Malformed{
            "gt_info_short_box",
            "{\"2\": [{\"bbox_obj\": [1, 2, 3], \"bbox_visib\": [1, 2, 3, "
            "4], " POSESYNTH_COUNTS ", \"visib_fract\": 0.5}]}",
            {"image 2, instance 0: 'bbox_obj' has 3 values, expected 4"}},
        Malformed{"gt_info_missing_visib_fract",
                  "{\"2\": [{" POSESYNTH_BOXES ", " POSESYNTH_COUNTS "}]}",
                  {"image 2, instance 0: key 'visib_fract' missing"}},
        Malformed{"gt_info_visib_fract_above_one",
                  "{\"2\": [{" POSESYNTH_BOXES ", " POSESYNTH_COUNTS
                  ", \"visib_fract\": 1.5}]}",
                  {"image 2, instance 0", "'visib_fract'", "[0, 1]"}},
        Malformed{
            "gt_info_string_count",
            "{\"2\": [{" POSESYNTH_BOXES
            ", \"px_count_all\": \"10\", \"px_count_valid\": 9, "
            "\"px_count_visib\": 8, \"visib_fract\": 0.5}]}",
            {"image 2, instance 0", "'px_count_all'", "expected a number"}}),
    [](const ::testing::TestParamInfo<Malformed>& info) {
      return std::string(info.param.name);
    });

#undef POSESYNTH_K
#undef POSESYNTH_R
#undef POSESYNTH_T
#undef POSESYNTH_BOXES
#undef POSESYNTH_COUNTS

}  // namespace
}  // namespace posesynth

#include "posesynth/io/models_info.h"

#include <gtest/gtest.h>

#include "io_testing.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

const std::string kLmoInfo =
    POSESYNTH_SOURCE_DIR "/data/lmo/models/models_info.json";

TEST(ModelsInfoTest, BundledLmoDiametersExtentsAndSymmetries) {
  const ModelsInfo info = ReadModelsInfo(kLmoInfo);
  ASSERT_EQ(info.size(), 8u);
  const std::map<int, double> diameters = {
      {1, 102.099}, {5, 201.404},  {6, 154.546},  {8, 261.472},
      {9, 108.999}, {10, 164.628}, {11, 175.889}, {12, 145.543}};
  for (const auto& [obj_id, diameter] : diameters) {
    ASSERT_EQ(info.count(obj_id), 1u) << obj_id;
    EXPECT_DOUBLE_EQ(info.at(obj_id).diameter_mm, diameter) << obj_id;
  }
  EXPECT_DOUBLE_EQ(info.at(1).min_mm.x(), -37.9343);
  EXPECT_DOUBLE_EQ(info.at(1).min_mm.z(), -45.8845);
  EXPECT_DOUBLE_EQ(info.at(1).size_mm.y(), 77.5992);

  // Only the egg box (10) and the glue (11) are symmetric in LM-O, each by
  // one rotation of about pi around z.
  for (const auto& [obj_id, model] : info) {
    EXPECT_EQ(model.IsSymmetric(), obj_id == 10 || obj_id == 11) << obj_id;
    EXPECT_TRUE(model.symmetries_continuous.empty()) << obj_id;
  }
  const Pose& egg_box = info.at(10).symmetries_discrete.at(0);
  ASSERT_EQ(info.at(10).symmetries_discrete.size(), 1u);
  EXPECT_NEAR(egg_box.rotation()(0, 0), -0.999964, 1e-5);
  EXPECT_NEAR(egg_box.rotation()(1, 2), 0.0158593, 1e-5);
  EXPECT_NEAR(egg_box.rotation()(2, 2), 0.999844, 1e-5);
  EXPECT_NEAR(egg_box.translation_mm().x(), 0.232611, 1e-12);
  EXPECT_NEAR(egg_box.translation_mm().y(), 0.694388, 1e-12);
  EXPECT_NEAR(egg_box.translation_mm().z(), -0.0792063, 1e-12);
  const Pose& glue = info.at(11).symmetries_discrete.at(0);
  ASSERT_EQ(info.at(11).symmetries_discrete.size(), 1u);
  EXPECT_NEAR(glue.rotation()(0, 1), 0.026679, 1e-5);
  EXPECT_NEAR(glue.translation_mm().x(), -0.262139, 1e-12);
  EXPECT_NEAR(glue.translation_mm().z(), 0.0321652, 1e-12);
  // Both are rotations by about 180 degrees.
  EXPECT_NEAR(
      RotationAngleBetween(egg_box.rotation(), Eigen::Matrix3d::Identity()),
      M_PI, 0.02);
  EXPECT_NEAR(
      RotationAngleBetween(glue.rotation(), Eigen::Matrix3d::Identity()), M_PI,
      0.03);
}

TEST(ModelsInfoTest, WriteReadRoundTrip) {
  ModelsInfo info;
  ModelInfo& a = info[3];
  a.diameter_mm = 123.456789012345;
  a.min_mm = Eigen::Vector3d(-1.5, -2.25, -3.125);
  a.size_mm = Eigen::Vector3d(3, 4.5, 6.25);
  Eigen::Matrix3d rotation;
  rotation << -1, 0, 0, 0, -1, 0, 0, 0, 1;
  a.symmetries_discrete.push_back(Pose(rotation, Eigen::Vector3d(0.5, -1, 2)));
  ContinuousSymmetry continuous;
  continuous.axis = Eigen::Vector3d(0, 1, 0);
  continuous.offset_mm = Eigen::Vector3d(1, 2, 3);
  a.symmetries_continuous.push_back(continuous);
  info[12].diameter_mm = 7.0;
  info[12].size_mm = Eigen::Vector3d(1, 2, 3);

  const io_testing::TempDir dir("models_info");
  const std::string path = dir.path() + "/sub/models_info.json";
  WriteModelsInfo(path, info);
  const ModelsInfo back = ReadModelsInfo(path);
  ASSERT_EQ(back.size(), 2u);
  const ModelInfo& b = back.at(3);
  EXPECT_DOUBLE_EQ(b.diameter_mm, a.diameter_mm);
  EXPECT_EQ(b.min_mm, a.min_mm);
  EXPECT_EQ(b.size_mm, a.size_mm);
  ASSERT_EQ(b.symmetries_discrete.size(), 1u);
  EXPECT_LT((b.symmetries_discrete[0].rotation() - rotation).norm(), 1e-12);
  EXPECT_EQ(b.symmetries_discrete[0].translation_mm(),
            Eigen::Vector3d(0.5, -1, 2));
  ASSERT_EQ(b.symmetries_continuous.size(), 1u);
  EXPECT_EQ(b.symmetries_continuous[0].axis, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(b.symmetries_continuous[0].offset_mm, Eigen::Vector3d(1, 2, 3));
  EXPECT_FALSE(back.at(12).IsSymmetric());
  EXPECT_DOUBLE_EQ(back.at(12).diameter_mm, 7.0);
}

TEST(ModelsInfoTest, ContinuousAxisIsNormalised) {
  const io_testing::TempDir dir("models_info_axis");
  const std::string path = dir.path() + "/models_info.json";
  io_testing::WriteFile(
      path,
      R"({"1": {"diameter": 10, "min_x": 0, "min_y": 0, "min_z": 0,
          "size_x": 1, "size_y": 1, "size_z": 1,
          "symmetries_continuous": [{"axis": [0, 0, 2], "offset": [0, 0, 0]}]}})");
  const ModelsInfo info = ReadModelsInfo(path);
  EXPECT_EQ(info.at(1).symmetries_continuous.at(0).axis,
            Eigen::Vector3d(0, 0, 1));
}

struct Malformed {
  const char* name;
  const char* content;
  std::vector<std::string> message_parts;
};

class ModelsInfoMalformedTest : public ::testing::TestWithParam<Malformed> {};

TEST_P(ModelsInfoMalformedTest, ErrorNamesFileAndProblem) {
  const Malformed& c = GetParam();
  const io_testing::TempDir dir(std::string("models_info_bad_") + c.name);
  const std::string path = dir.path() + "/" + c.name + ".json";
  io_testing::WriteFile(path, c.content);
  std::vector<std::string> parts = c.message_parts;
  parts.push_back(path);
  io_testing::ExpectErrorContains([&] { ReadModelsInfo(path); }, parts);
}

#define POSESYNTH_EXTENT                                                     \
  "\"min_x\": 0, \"min_y\": 0, \"min_z\": 0, \"size_x\": 1, \"size_y\": 1, " \
  "\"size_z\": 1"

INSTANTIATE_TEST_SUITE_P(
    Files, ModelsInfoMalformedTest,
    ::testing::Values(
        Malformed{"empty", "", {"empty"}},
        Malformed{"not_json", "{\"1\": {\"diameter\": 1", {"not valid JSON"}},
        Malformed{"array", "[1, 2]", {"expected an object"}},
        Malformed{"no_diameter",
                  "{\"4\": {" POSESYNTH_EXTENT "}}",
                  {"object 4", "'diameter' missing"}},
        Malformed{"string_diameter",
                  "{\"4\": {\"diameter\": \"big\", " POSESYNTH_EXTENT "}}",
                  {"object 4", "'diameter'", "expected a number"}},
        Malformed{"nan_diameter",
                  "{\"4\": {\"diameter\": NaN, " POSESYNTH_EXTENT "}}",
                  {"not valid JSON"}},
        Malformed{"bad_id",
                  "{\"x4\": {\"diameter\": 1, " POSESYNTH_EXTENT "}}",
                  {"object id 'x4'"}},
        Malformed{"short_symmetry",
                  "{\"10\": {\"diameter\": 1, " POSESYNTH_EXTENT
                  ", \"symmetries_discrete\": [[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, "
                  "1, 0, 0, 0, 0]]}}",
                  {"object 10",
                   "'symmetries_discrete' has 15 values, "
                   "expected 16"}},
        Malformed{"bad_last_row",
                  "{\"10\": {\"diameter\": 1, " POSESYNTH_EXTENT
                  ", \"symmetries_discrete\": [[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, "
                  "1, 0, 0, 0, 1, 1]]}}",
                  {"object 10", "last row"}},
        Malformed{"not_rotation",
                  "{\"10\": {\"diameter\": 1, " POSESYNTH_EXTENT
                  ", \"symmetries_discrete\": [[2, 0, 0, 0, 0, 1, 0, 0, 0, 0, "
                  "1, 0, 0, 0, 0, 1]]}}",
                  {"object 10: 'symmetries_discrete' is not a rotation"}},
        Malformed{"continuous_no_offset",
                  "{\"11\": {\"diameter\": 1, " POSESYNTH_EXTENT
                  ", \"symmetries_continuous\": [{\"axis\": [0, 0, 1]}]}}",
                  {"object 11", "'offset' missing"}},
        Malformed{"continuous_zero_axis",
                  "{\"11\": {\"diameter\": 1, " POSESYNTH_EXTENT
                  ", \"symmetries_continuous\": [{\"axis\": [0, 0, 0], "
                  "\"offset\": [0, 0, 0]}]}}",
                  {"object 11", "axis is zero"}}),
    [](const ::testing::TestParamInfo<Malformed>& info) {
      return std::string(info.param.name);
    });

#undef POSESYNTH_EXTENT

TEST(ModelsInfoTest, MissingFileIsAnError) {
  io_testing::ExpectErrorContains(
      [] { ReadModelsInfo("/nonexistent/models_info.json"); },
      {"/nonexistent/models_info.json", "missing"});
}

}  // namespace
}  // namespace posesynth

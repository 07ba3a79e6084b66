#include "posesynth/io/bop_camera.h"

#include <gtest/gtest.h>

#include "io_testing.h"

namespace posesynth {
namespace {

TEST(BopCameraTest, ReadsTheBundledLmoCamera) {
  const DatasetCamera lmo =
      ReadCameraJson(POSESYNTH_SOURCE_DIR "/data/lmo/camera.json");
  EXPECT_DOUBLE_EQ(lmo.camera.fx(), 572.4114);
  EXPECT_DOUBLE_EQ(lmo.camera.fy(), 573.57043);
  EXPECT_DOUBLE_EQ(lmo.camera.cx(), 325.2611);
  EXPECT_DOUBLE_EQ(lmo.camera.cy(), 242.04899);
  EXPECT_EQ(lmo.camera.width(), 640);
  EXPECT_EQ(lmo.camera.height(), 480);
  EXPECT_DOUBLE_EQ(lmo.depth_scale, 1.0);
}

TEST(BopCameraTest, WrittenCameraReadsBackExactly) {
  const io_testing::TempDir dir("bop_camera_round_trip");
  const std::string path = dir.path() + "/camera.json";
  const Camera camera(571.25, 573.0625, 80.5, 59.75, 160, 120);
  WriteCameraJson(path, camera, 0.1);
  const DatasetCamera read = ReadCameraJson(path);
  EXPECT_EQ(read.camera.BopK(), camera.BopK());
  EXPECT_EQ(read.camera.width(), 160);
  EXPECT_EQ(read.camera.height(), 120);
  EXPECT_EQ(read.depth_scale, 0.1);
}

TEST(BopCameraTest, ErrorNamesFileAndKey) {
  const io_testing::TempDir dir("bop_camera_errors");
  const std::string path = dir.path() + "/camera.json";
  io_testing::WriteFile(path, R"({"cx": 80, "cy": 60, "fx": 570, "width": 160,)"
                              R"( "height": 120, "depth_scale": 1})");
  io_testing::ExpectErrorContains([&] { ReadCameraJson(path); }, {path, "fy"});
  io_testing::WriteFile(path,
                        R"({"cx": 80, "cy": 60, "fx": 570, "fy": 570,)"
                        R"( "width": 0, "height": 120, "depth_scale": 1})");
  io_testing::ExpectErrorContains([&] { ReadCameraJson(path); },
                                  {path, "size 0x120"});
}

}  // namespace
}  // namespace posesynth

// Each LM-O forest shipped in models/ (models/README.md) loads, is for the 8
// LM-O objects, and on the bundled real LM-O colour frames, given a
// stand-in depth by posesynth_stand_in_depth, finds each object: its
// visible pixels have a higher mean object probability than the pixels
// outside it (a forest that knew nothing of the objects would fail this for
// about half of them).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/mesh.h"
#include "posesynth/render/renderer.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kLmoRoot = POSESYNTH_SOURCE_DIR "/data/lmo";
const std::string kStandInApp =
    POSESYNTH_BINARY_DIR "/posesynth_stand_in_depth";

class ShippedForest : public ::testing::TestWithParam<std::string> {
 protected:
  static Forest Load() {
    return Forest::Load(POSESYNTH_SOURCE_DIR "/models/" + GetParam());
  }
  // The file's path as one word ("lmo/forest.bin" -> "lmo_forest").
  static std::string ParamName() {
    std::string name = GetParam().substr(0, GetParam().find('.'));
    std::replace(name.begin(), name.end(), '/', '_');
    return name;
  }
};

TEST_P(ShippedForest, IsForTheEightLmoObjects) {
  const Forest forest = Load();
  std::vector<int> obj_ids;
  for (const ForestObject& object : forest.objects()) {
    obj_ids.push_back(object.obj_id);
  }
  EXPECT_EQ(obj_ids, (std::vector<int>{1, 5, 6, 8, 9, 10, 11, 12}));
  EXPECT_EQ(forest.trees().size(), 3u);
}

TEST_P(ShippedForest, FindsTheObjectsOfRealColourFramesOnAStandInDepth) {
  const std::string dir =
      testing::ProcessTestDir("shipped_forest_test_" + ParamName());
  fs::remove_all(dir);
  const std::string log = dir + ".log";
  ASSERT_EQ(
      testing::RunProgram(
          kStandInApp, "--dataset=" + kLmoRoot + " --output_dir=" + dir, log),
      0)
      << testing::ReadText(log);
  const BopDataset dataset(dir);
  const Forest forest = Load();
  std::unique_ptr<Renderer> renderer;
  std::map<int, int> mesh_ids;
  int instances = 0, separated = 0;
  for (int scene_id : dataset.SceneIds("test")) {
    for (int im_id : dataset.ImageIds("test", scene_id)) {
      const Frame frame = dataset.LoadFrame("test", scene_id, im_id);
      if (!renderer) {
        renderer = std::make_unique<Renderer>(frame.camera.width(),
                                              frame.camera.height());
      }
      std::vector<RenderObject> objects;
      for (size_t k = 0; k < frame.gt.size(); ++k) {
        const int obj_id = frame.gt[k].obj_id;
        if (!mesh_ids.count(obj_id)) {
          mesh_ids[obj_id] = renderer->AddMesh(
              Decimate(dataset.LoadModel(obj_id).mesh, 20000));
        }
        objects.push_back(
            {mesh_ids[obj_id], frame.gt[k].pose, static_cast<uint16_t>(k + 1)});
      }
      const cv::Mat label = renderer->Render(frame.camera, objects).label;
      const ForestPrediction prediction =
          forest.Predict(frame.rgb, frame.depth_mm);
      for (size_t k = 0; k < frame.gt.size(); ++k) {
        const cv::Mat visible = label == static_cast<int>(k + 1);
        if (cv::countNonZero(visible) < 200) continue;
        const cv::Mat& probability =
            prediction.ForObject(frame.gt[k].obj_id).probability;
        const double inside = cv::mean(probability, visible)[0];
        const double outside = cv::mean(probability, ~visible)[0];
        ++instances;
        separated += inside > outside;
        EXPECT_GT(inside, outside)
            << "object " << frame.gt[k].obj_id << " in image " << im_id;
      }
    }
  }
  fs::remove_all(dir);
  EXPECT_GE(instances, 20);
  EXPECT_EQ(separated, instances);
}

// The forest of the CNN energies and the one for real frames.
INSTANTIATE_TEST_SUITE_P(Models, ShippedForest,
                         ::testing::Values("forest_lmo_transfer.bin",
                                           "lmo/forest.bin"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name =
                               info.param.substr(0, info.param.find('.'));
                           std::replace(name.begin(), name.end(), '/', '_');
                           return name;
                         });

}  // namespace
}  // namespace posesynth

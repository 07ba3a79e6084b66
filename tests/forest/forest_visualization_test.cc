// WriteForestVisualization on the forest and held-out tables of the shared
// LM-O test data (set-up test TestData.forest_bop).

#include "posesynth/forest/forest_visualization.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../shared_test_data.h"
#include "posesynth/io/image_io.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

TEST(ForestVisualizationTest, WritesEveryObjectsImagesForTheFirstFrames) {
  const std::string data = testing::SharedTestData("forest_bop");
  const Forest forest = Forest::Load(data + "/forest.bin");
  const BopDataset dataset(data + "/dataset");
  ForestVisualizationOptions options;
  options.split = "test";
  options.max_images = 2;
  options.num_threads = 2;
  options.max_render_triangles = 3000;
  options.output_dir = (fs::temp_directory_path() /
                        ("forest_visualization_" + std::to_string(getpid())))
                           .string();
  const std::vector<std::string> stems =
      WriteForestVisualization(forest, dataset, options);
  ASSERT_EQ(stems.size(), 2u);
  EXPECT_EQ(stems[0], options.output_dir + "/000000_000000");
  EXPECT_NE(stems[0], stems[1]);
  for (const std::string& stem : stems) {
    const cv::Mat rgb = ReadColorImage(stem + "_rgb.png");
    EXPECT_EQ(rgb.type(), CV_8UC3);
    for (const ForestObject& object : forest.objects()) {
      const std::string prefix = stem + "_obj" + std::to_string(object.obj_id);
      EXPECT_EQ(ReadMaskImage(prefix + "_probability.png").size(), rgb.size());
      std::vector<std::string> coordinates = {"_truth", "_combined"};
      for (size_t t = 0; t < forest.trees().size(); ++t) {
        coordinates.push_back("_tree" + std::to_string(t));
      }
      for (const std::string& name : coordinates) {
        EXPECT_EQ(ReadColorImage(prefix + name + "_coordinates.png").size(),
                  rgb.size())
            << prefix << name;
      }
    }
  }
  fs::remove_all(options.output_dir);
}

}  // namespace
}  // namespace posesynth

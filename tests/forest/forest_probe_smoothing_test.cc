// Forests whose features probe filtered images (ProbeSmoothing): the file
// records the filters, training checks them, and version 1 files (before
// the filters) still load. What the filters do to noisy images is tested in
// forest_bop_test.cc, on the generator's sensor noise.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "posesynth/core/error.h"
#include "posesynth/forest/forest.h"
#include "synthetic_scene_testing.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticScene;
using testing::MakeSyntheticTrainingSet;
using testing::SyntheticScene;

constexpr int kWidth = 96;
constexpr int kHeight = 72;

ProbeSmoothing Filters() {
  ProbeSmoothing smoothing;
  smoothing.color_sigma_px = 2.0;
  smoothing.depth_median_px = 5;
  return smoothing;
}

// SmallForestParameters with the given filters.
ForestParameters SmallParameters(const ProbeSmoothing& smoothing) {
  ForestParameters parameters = testing::SmallForestParameters();
  parameters.probe_smoothing = smoothing;
  return parameters;
}

// Both forests give the same prediction of the scene, bit for bit.
void ExpectSamePrediction(const Forest& a, const Forest& b,
                          const SyntheticScene& scene) {
  EXPECT_TRUE(testing::SamePrediction(a.Predict(scene.bgr, scene.depth_mm),
                                      b.Predict(scene.bgr, scene.depth_mm)));
}

std::string ReadBytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(file)),
                     std::istreambuf_iterator<char>());
}

std::string TempPath(const std::string& name) {
  return std::string(POSESYNTH_BINARY_DIR) + "/forest_smoothing_test_" + name;
}

class ForestProbeSmoothingTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Rng rng(2016);
    std::vector<SyntheticScene> train;
    for (int i = 0; i < 12; ++i) {
      train.push_back(MakeSyntheticScene(kWidth, kHeight, &rng));
    }
    for (int i = 0; i < 4; ++i) {
      test_scenes_->push_back(MakeSyntheticScene(kWidth, kHeight, &rng));
    }
    Rng draw_a(7), draw_b(7);  // the same training pixels for both
    *unfiltered_ =
        Forest::Train(MakeSyntheticTrainingSet(train, &draw_a),
                      SmallParameters(ProbeSmoothing()), 42, 2, false);
    *filtered_ =
        Forest::Train(MakeSyntheticTrainingSet(train, &draw_b, Filters()),
                      SmallParameters(Filters()), 42, 2, false);
  }

  static inline std::vector<SyntheticScene>* test_scenes_ =
      new std::vector<SyntheticScene>();
  static inline Forest* unfiltered_ = new Forest();
  static inline Forest* filtered_ = new Forest();
};

TEST_F(ForestProbeSmoothingTest, TheFileRecordsTheFilters) {
  const std::string path = TempPath("filtered.bin");
  filtered_->Save(path);
  const Forest loaded = Forest::Load(path);
  EXPECT_EQ(loaded.parameters().probe_smoothing, Filters());
  ExpectSamePrediction(*filtered_, loaded, test_scenes_->front());
}

TEST_F(ForestProbeSmoothingTest, PredictionProbesTheFilteredImages) {
  // A test scene with a grey level of noise per pixel, so that filtering
  // changes the responses.
  SyntheticScene scene = test_scenes_->front();
  Rng rng(5);
  scene.bgr = scene.bgr.clone();
  for (auto it = scene.bgr.begin<cv::Vec3b>(); it != scene.bgr.end<cv::Vec3b>();
       ++it) {
    for (int c = 0; c < 3; ++c) {
      (*it)[c] = cv::saturate_cast<uint8_t>((*it)[c] + rng.Gaussian(0, 10));
    }
  }
  const ForestPrediction prediction =
      filtered_->Predict(scene.bgr, scene.depth_mm);
  const FeatureImage filtered_image(scene.bgr, scene.depth_mm, Filters());
  const FeatureImage raw_image(scene.bgr, scene.depth_mm);
  int raw_leaf_differs = 0;
  for (size_t t = 0; t < filtered_->trees().size(); ++t) {
    const DecisionTree& tree = filtered_->trees()[t];
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const float depth_mm = filtered_image.DepthMm(x, y);
        const int leaf = tree.FindLeaf(filtered_image, x, y, depth_mm);
        ASSERT_EQ(prediction.objects[0].tree_probability[t].at<float>(y, x),
                  tree.leaves()[leaf].class_probability[1])
            << "tree " << t << " pixel " << x << "," << y;
        raw_leaf_differs +=
            tree.FindLeaf(raw_image, x, y, raw_image.DepthMm(x, y)) != leaf;
      }
    }
  }
  // The check above tells the filtered from the raw image apart.
  EXPECT_GT(raw_leaf_differs, 0);
}

TEST_F(ForestProbeSmoothingTest, TrainingRefusesImagesFilteredOtherwise) {
  Rng rng(1);
  const TrainingSet unfiltered_images =
      MakeSyntheticTrainingSet({test_scenes_->front()}, &rng);
  try {
    Forest::Train(unfiltered_images, SmallParameters(Filters()), 1, 1, false);
    ADD_FAILURE() << "training did not fail";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("filtered"), std::string::npos)
        << error.what();
  }
}

uint64_t Fnv1a64(const std::string& bytes) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    hash ^= static_cast<uint8_t>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// The bytes of a version 2 file of the forest saved at `path` (version 3):
// the magic, the version, then what version 3 stores deflated after its
// uncompressed size, with the checksum of those bytes.
std::string VersionTwoBytes(const std::string& path) {
  const std::string file = ReadBytes(path);
  constexpr size_t kHeader = 8 + 4;
  uint64_t size;
  std::memcpy(&size, file.data() + kHeader, sizeof(size));
  std::string bytes(kHeader + size, '\0');
  std::memcpy(bytes.data(), file.data(), kHeader);
  uLongf out_size = size;
  EXPECT_EQ(
      uncompress(reinterpret_cast<Bytef*>(bytes.data() + kHeader), &out_size,
                 reinterpret_cast<const Bytef*>(file.data() + kHeader +
                                                sizeof(uint64_t)),
                 file.size() - kHeader - sizeof(uint64_t)),
      Z_OK);
  // The checksum covers the version too.
  const uint32_t version = 2;
  std::memcpy(&bytes[8], &version, sizeof(version));
  bytes.resize(bytes.size() - sizeof(uint64_t));
  const uint64_t checksum = Fnv1a64(bytes);
  bytes.append(reinterpret_cast<const char*>(&checksum), sizeof(checksum));
  return bytes;
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Version 2 is version 3 uncompressed; its checksum covers the same bytes.
TEST_F(ForestProbeSmoothingTest, VersionTwoFilesLoadAsTheyWere) {
  const std::string path = TempPath("filtered_v3.bin");
  filtered_->Save(path);
  const std::string old_path = TempPath("version2.bin");
  WriteFile(old_path, VersionTwoBytes(path));
  const Forest loaded = Forest::Load(old_path);
  EXPECT_EQ(loaded.parameters().ToString(), filtered_->parameters().ToString());
  ExpectSamePrediction(*filtered_, loaded, test_scenes_->front());
  // Compression keeps less than half of the bytes.
  EXPECT_LT(ReadBytes(path).size(), ReadBytes(old_path).size() / 2);
}

// Version 1 predates the filters: version 2's layout without the 12 bytes
// (double sigma, int32 window) after the other parameters, and the FNV-1a
// 64 checksum of all bytes before it at the end.
TEST_F(ForestProbeSmoothingTest, VersionOneFilesLoadUnfiltered) {
  const std::string path = TempPath("unfiltered.bin");
  unfiltered_->Save(path);
  std::string bytes = VersionTwoBytes(path);
  bytes.resize(bytes.size() - sizeof(uint64_t));  // the checksum
  const uint32_t version = 1;
  std::memcpy(&bytes[8], &version, sizeof(version));
  // magic 8, version 4, object count 8, per object id 4 + box 24, then the
  // parameters: 5 int32, a double, an int32, a double.
  const size_t filters_at =
      8 + 4 + 8 + unfiltered_->objects().size() * 28 + 5 * 4 + 8 + 4 + 8;
  bytes.erase(filters_at, sizeof(double) + sizeof(int32_t));
  const uint64_t checksum = Fnv1a64(bytes);
  bytes.append(reinterpret_cast<const char*>(&checksum), sizeof(checksum));
  const std::string old_path = TempPath("version1.bin");
  WriteFile(old_path, bytes);
  const Forest loaded = Forest::Load(old_path);
  EXPECT_EQ(loaded.parameters().ToString(),
            unfiltered_->parameters().ToString());
  EXPECT_EQ(loaded.parameters().probe_smoothing, ProbeSmoothing());
  ExpectSamePrediction(*unfiltered_, loaded, test_scenes_->front());
}

}  // namespace
}  // namespace posesynth

#include "posesynth/forest/forest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "posesynth/core/error.h"
#include "synthetic_scene_testing.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticScene;
using testing::MakeSyntheticTrainingSet;
using testing::SamePrediction;
using testing::SmallForestParameters;
using testing::SyntheticScene;

constexpr int kWidth = 96;
constexpr int kHeight = 72;

class ForestTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Rng rng(2014);
    std::vector<SyntheticScene> train;
    for (int i = 0; i < 12; ++i) {
      train.push_back(MakeSyntheticScene(kWidth, kHeight, &rng));
    }
    for (int i = 0; i < 4; ++i) {
      test_scenes_->push_back(MakeSyntheticScene(kWidth, kHeight, &rng));
    }
    *training_set_ = MakeSyntheticTrainingSet(train, &rng);
    *forest_ =
        Forest::Train(*training_set_, SmallForestParameters(), 42, 2, false);
  }

  static std::string TempPath(const std::string& name) {
    return std::string(POSESYNTH_BINARY_DIR) + "/forest_test_" + name;
  }

  static std::string ReadBytes(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(file)),
                       std::istreambuf_iterator<char>());
  }
  static void WriteBytes(const std::string& path, const std::string& bytes) {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }

  static inline std::vector<SyntheticScene>* test_scenes_ =
      new std::vector<SyntheticScene>();
  static inline TrainingSet* training_set_ = new TrainingSet();
  static inline Forest* forest_ = new Forest();
};

TEST_F(ForestTest, SegmentsAndRegressesCoordinatesOnHeldOutScenes) {
  for (int k = 0; k < testing::kNumSyntheticObjects; ++k) {
    int64_t intersection = 0, united = 0, object_pixels = 0, all_pixels = 0;
    std::vector<float> errors_mm;
    for (const SyntheticScene& scene : *test_scenes_) {
      const ForestPrediction prediction =
          forest_->Predict(scene.bgr, scene.depth_mm);
      const ObjectPrediction& object = prediction.ForObject(k + 1);
      ASSERT_EQ(object.num_trees(), 3);
      for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
          const bool truth = scene.object.at<int>(y, x) == k;
          const bool predicted = object.probability.at<float>(y, x) > 0.5f;
          intersection += truth && predicted;
          united += truth || predicted;
          object_pixels += truth;
          ++all_pixels;
          if (!truth) continue;
          const cv::Vec3f c = object.CombinedCoordinateMm(x, y);
          const cv::Vec3f g = scene.coordinates_mm.at<cv::Vec3f>(y, x);
          errors_mm.push_back(
              std::isnan(c[0]) ? 1e9f : static_cast<float>(cv::norm(c - g)));
        }
      }
    }
    const double iou = static_cast<double>(intersection) / united;
    // The trivial predictors: "nothing is the object" has IoU 0, "everything
    // is" has IoU = object share of the image (about 10% here).
    const double trivial_iou = static_cast<double>(object_pixels) / all_pixels;
    // The spheres' colours differ from the wall's and their depth stands out,
    // so only a ring of boundary pixels (about 2/r = 17% of a sphere of
    // radius 12 px) is hard: 0.7 leaves room for those and for noise.
    EXPECT_GT(iou, 0.7) << "object " << k + 1;
    EXPECT_GT(iou, 5.0 * trivial_iou) << "object " << k + 1;

    std::nth_element(errors_mm.begin(),
                     errors_mm.begin() + errors_mm.size() / 2, errors_mm.end());
    const float median_mm = errors_mm[errors_mm.size() / 2];
    const float diameter_mm = 2.0f * testing::kSphereRadiusMm[k];
    // Predicting the centre gives r = 0.5 diameter on every pixel. A mode of
    // a leaf whose pixels share one 5x5x5 cell (cells of 0.2 diameter)
    // lies within about 0.1 diameter of the truth: 0.15 diameter is a floor
    // that a forest regressing surface regions passes and the centre misses
    // by a factor of 3.
    EXPECT_LT(median_mm, 0.15f * diameter_mm) << "object " << k + 1;
  }
}

TEST_F(ForestTest, CombinesTreesByNormalisedProduct) {
  const SyntheticScene& scene = test_scenes_->front();
  const ForestPrediction prediction =
      forest_->Predict(scene.bgr, scene.depth_mm);
  int checked = 0;
  for (int y = 0; y < kHeight; y += 3) {
    for (int x = 0; x < kWidth; x += 3) {
      std::vector<double> product(3, 1.0);
      for (int t = 0; t < 3; ++t) {
        double background = 1.0;
        for (int k = 0; k < 2; ++k) {
          const float p =
              prediction.objects[k].tree_probability[t].at<float>(y, x);
          product[k + 1] *= p;
          background -= p;
        }
        product[0] *= std::max(0.0, background);
      }
      const double sum = product[0] + product[1] + product[2];
      for (int k = 0; k < 2; ++k) {
        const double expected = sum > 0.0 ? product[k + 1] / sum : 0.0;
        EXPECT_NEAR(prediction.objects[k].probability.at<float>(y, x), expected,
                    1e-4);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST_F(ForestTest, PixelsWithoutDepthGetNoPrediction) {
  SyntheticScene scene = test_scenes_->front();
  cv::Mat depth = scene.depth_mm.clone();
  depth.rowRange(10, 20).setTo(0.0f);
  const ForestPrediction prediction = forest_->Predict(scene.bgr, depth);
  for (const ObjectPrediction& object : prediction.objects) {
    for (int y = 10; y < 20; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        ASSERT_EQ(object.probability.at<float>(y, x), 0.0f);
        for (int t = 0; t < object.num_trees(); ++t) {
          ASSERT_EQ(object.tree_probability[t].at<float>(y, x), 0.0f);
          ASSERT_TRUE(
              std::isnan(object.tree_coordinates_mm[t].at<cv::Vec3f>(y, x)[0]));
        }
      }
    }
  }
  EXPECT_THROW(prediction.ForObject(3), Error);
}

TEST_F(ForestTest, TrainingDependsOnTheSeedNotOnTheThreads) {
  TrainingSet small = *training_set_;
  small.pixels.resize(small.pixels.size() / 4);
  ForestParameters parameters = SmallForestParameters();
  parameters.features_per_node = 40;
  const std::string one = TempPath("one_thread.bin");
  const std::string two = TempPath("two_threads.bin");
  const std::string other = TempPath("other_seed.bin");
  Forest::Train(small, parameters, 5, 1, false).Save(one);
  Forest::Train(small, parameters, 5, 2, false).Save(two);
  Forest::Train(small, parameters, 6, 2, false).Save(other);
  EXPECT_EQ(ReadBytes(one), ReadBytes(two));
  EXPECT_NE(ReadBytes(one), ReadBytes(other));
  const SyntheticScene& scene = test_scenes_->front();
  EXPECT_TRUE(
      SamePrediction(Forest::Load(one).Predict(scene.bgr, scene.depth_mm, 1),
                     Forest::Load(two).Predict(scene.bgr, scene.depth_mm, 2)));
}

TEST_F(ForestTest, SaveLoadPredictIsBitIdentical) {
  const std::string path = TempPath("roundtrip.bin");
  forest_->Save(path);
  const Forest loaded = Forest::Load(path);
  EXPECT_EQ(loaded.seed(), 42u);
  EXPECT_EQ(loaded.num_training_pixels(),
            static_cast<int64_t>(training_set_->pixels.size()));
  EXPECT_EQ(loaded.parameters().ToString(), SmallForestParameters().ToString());
  ASSERT_EQ(loaded.objects().size(), 2u);
  EXPECT_EQ(loaded.objects()[1].obj_id, 2);
  EXPECT_EQ(loaded.objects()[1].box_size_mm, forest_->objects()[1].box_size_mm);
  for (const SyntheticScene& scene : *test_scenes_) {
    EXPECT_TRUE(SamePrediction(forest_->Predict(scene.bgr, scene.depth_mm),
                               loaded.Predict(scene.bgr, scene.depth_mm)));
  }
  const std::string again = TempPath("roundtrip_again.bin");
  loaded.Save(again);
  EXPECT_EQ(ReadBytes(path), ReadBytes(again));
}

void ExpectLoadFails(const std::string& path, const std::string& message_part) {
  try {
    Forest::Load(path);
    ADD_FAILURE() << "loading " << path << " did not fail";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(message_part), std::string::npos) << message;
  }
}

TEST_F(ForestTest, CorruptTruncatedAndForeignFilesAreRefused) {
  const std::string path = TempPath("good.bin");
  forest_->Save(path);
  const std::string bytes = ReadBytes(path);

  const std::string truncated = TempPath("truncated.bin");
  WriteBytes(truncated, bytes.substr(0, bytes.size() / 2));
  ExpectLoadFails(truncated, "truncated");
  WriteBytes(truncated, bytes.substr(0, 10));
  ExpectLoadFails(truncated, "truncated");

  const std::string corrupt = TempPath("corrupt.bin");
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  WriteBytes(corrupt, flipped);
  ExpectLoadFails(corrupt, "corrupt");

  const std::string foreign = TempPath("foreign.bin");
  WriteBytes(foreign, "\x89PNG\r\n\x1a\n and then some more bytes of an image");
  ExpectLoadFails(foreign, "not a posesynth forest");

  const std::string version = TempPath("version.bin");
  std::string newer = bytes;
  newer[8] = static_cast<char>(kForestFileVersion + 1);
  WriteBytes(version, newer);
  ExpectLoadFails(version, "version");

  ExpectLoadFails(TempPath("missing.bin"), "cannot open");
}

TEST(ForestTrainingTest, RejectsBadParametersAndEmptySets) {
  TrainingSet empty;
  empty.objects = testing::SyntheticObjects();
  EXPECT_THROW(Forest::Train(empty, ForestParameters(), 1, 1, false), Error);
  ForestParameters bad;
  bad.num_trees = 0;
  EXPECT_THROW(Forest::Train(empty, bad, 1, 1, false), Error);
  EXPECT_THROW(
      Forest().Predict(cv::Mat(4, 4, CV_8UC3), cv::Mat(4, 4, CV_32FC1)), Error);
}

}  // namespace
}  // namespace posesynth

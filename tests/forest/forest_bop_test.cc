// The forest on a tiny synthetic BOP dataset of real LM-O models, generated
// and trained once per ctest run (set-up test TestData.forest_bop): trained
// on cluttered tables, evaluated on other, held-out tables.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <tuple>

#include "../shared_test_data.h"
#include "forest_bop_testing.h"
#include "posesynth/core/rng.h"
#include "posesynth/forest/forest.h"
#include "posesynth/forest/forest_evaluation.h"
#include "posesynth/forest/forest_training_data.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/image_io.h"

namespace posesynth {
namespace {

class ForestBopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The dataset and the forest are shared and only read (set-up test
    // TestData.forest_bop, tests/data_programs/make_test_data.cc): training
    // tables and held-out test tables of LM-O 6 and 8 at 160x120, and the
    // forest trained on the training tables (forest_bop_testing.h).
    const std::string data = testing::SharedTestData("forest_bop");
    *root_ = data + "/dataset";
    *forest_ = Forest::Load(data + "/forest.bin");
  }

  // The forest's training set, drawn again as the forest's was, once per
  // test process and only by the tests that read it.
  static const TrainingSet& Training() {
    static const TrainingSet* training_set = new TrainingSet(BuildTrainingSet(
        BopDataset(*root_), testing::ForestBopTrainingOptions(),
        Rng(testing::kForestBopTrainingSetSeed)));
    return *training_set;
  }

  static inline std::string* root_ = new std::string();
  static inline Forest* forest_ = new Forest();
};

TEST_F(ForestBopTest, TrainingPixelsAreLabelledObjectsAndBackground) {
  const std::vector<int64_t> counts = Training().ClassCounts();
  ASSERT_EQ(counts.size(), 3u);
  for (int64_t count : counts) EXPECT_GT(count, 1000);
  // Each image's background samples stand for all of its background
  // pixels with depth: their weights sum to that count.
  const BopDataset dataset(*root_);
  const std::vector<std::pair<int, int>> frames =
      SplitImages(dataset, "train", 0);
  ASSERT_EQ(frames.size(), Training().images.size());
  std::vector<double> background_weight(frames.size(), 0.0);
  for (const TrainingPixel& pixel : Training().pixels) {
    EXPECT_GE(pixel.weight, 1.0f);
    if (pixel.object < 0) background_weight[pixel.image] += pixel.weight;
  }
  for (size_t f = 0; f < frames.size(); f += 7) {
    const auto [scene_id, im_id] = frames[f];
    const Frame frame = dataset.LoadFrame("train", scene_id, im_id);
    const FeatureImage& image = Training().images[f];
    cv::Mat visible = cv::Mat::zeros(frame.rgb.size(), CV_8UC1);
    for (size_t i = 0; i < frame.gt.size(); ++i) {
      visible |= ReadMaskImage(
          dataset.MaskVisibPath("train", scene_id, im_id, static_cast<int>(i)));
    }
    int background_pixels = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        background_pixels +=
            image.HasDepth(x, y) && visible.at<uint8_t>(y, x) == 0;
      }
    }
    EXPECT_NEAR(background_weight[f], background_pixels,
                1e-3 * background_pixels)
        << "image " << f;
  }
  // Object coordinates lie on the model, inside its models_info box.
  for (const TrainingPixel& pixel : Training().pixels) {
    if (pixel.object < 0) continue;
    const ForestObject& object = Training().objects[pixel.object];
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(pixel.coordinates_mm[a], object.box_min_mm[a] - 2.0f);
      ASSERT_LE(pixel.coordinates_mm[a],
                object.box_min_mm[a] + object.box_size_mm[a] + 2.0f);
    }
  }
}

TEST_F(ForestBopTest, LeafPixelsExtendTheStructuresDraw) {
  // More pixels for the leaves: every visible object pixel (no instance at
  // 160x120 has 20000) and 3000 of each image's background.
  TrainingDataOptions options = testing::ForestBopTrainingOptions();
  options.leaf_object_pixels_per_image = 20000;
  options.leaf_background_pixels_per_image = 3000;
  const TrainingSet dense = BuildTrainingSet(
      BopDataset(*root_), options, Rng(testing::kForestBopTrainingSetSeed));
  // The structure's pixels are those drawn without leaf pixels.
  ASSERT_EQ(dense.pixels.size(), Training().pixels.size());
  for (size_t i = 0; i < dense.pixels.size(); ++i) {
    const TrainingPixel& a = dense.pixels[i];
    const TrainingPixel& b = Training().pixels[i];
    ASSERT_TRUE(a.image == b.image && a.x == b.x && a.y == b.y &&
                a.object == b.object)
        << "pixel " << i;
    // Each now stands for fewer image pixels: the leaves count more.
    EXPECT_LE(a.weight, b.weight) << "pixel " << i;
  }
  // Leaf pixels are other pixels; an object's draw takes every candidate,
  // so each stands for itself.
  std::set<std::tuple<int, int, int>> structure;
  for (const TrainingPixel& p : dense.pixels) {
    structure.insert({p.image, p.x, p.y});
  }
  ASSERT_GT(dense.leaf_pixels.size(), dense.pixels.size());
  for (const TrainingPixel& p : dense.leaf_pixels) {
    ASSERT_EQ(structure.count({p.image, p.x, p.y}), 0u)
        << "image " << p.image << " (" << p.x << ", " << p.y << ")";
    if (p.object >= 0) {
      ASSERT_EQ(p.weight, 1.0f);
    }
  }
  // Horvitz-Thompson stays exact: per image, the background weights of
  // both draws sum to those of the structure's draw alone (the image's
  // background pixels with depth, checked above).
  std::vector<double> dense_weight(dense.images.size(), 0.0);
  std::vector<double> sparse_weight(dense.images.size(), 0.0);
  for (const std::vector<TrainingPixel>* list :
       {&dense.pixels, &dense.leaf_pixels}) {
    for (const TrainingPixel& p : *list) {
      if (p.object < 0) dense_weight[p.image] += p.weight;
    }
  }
  for (const TrainingPixel& p : Training().pixels) {
    if (p.object < 0) sparse_weight[p.image] += p.weight;
  }
  for (size_t f = 0; f < dense.images.size(); ++f) {
    EXPECT_NEAR(dense_weight[f], sparse_weight[f], 1e-3 * sparse_weight[f])
        << "image " << f;
  }
}

TEST_F(ForestBopTest, SegmentsAndRegressesHeldOutScenesFarAboveTrivial) {
  const BopDataset dataset(*root_);
  const std::vector<ObjectForestAccuracy> accuracies =
      EvaluateForest(*forest_, dataset, "test", 0, 3000, 2, false);
  ASSERT_EQ(accuracies.size(), testing::kForestBopObjIds.size());
  for (const ObjectForestAccuracy& a : accuracies) {
    std::printf(
        "obj %d: IoU %.3f (trivial %.3f); all visible: median %.1f mm "
        "(centre %.1f mm), within 2 cm %.3f (centre %.3f); segmented: "
        "median %.1f mm, within 2 cm %.3f; neighbours jumping %.3f (truth "
        "%.3f)\n",
        a.obj_id, a.iou, a.trivial_iou, a.median_error_mm,
        a.trivial_median_error_mm, a.within_20mm, a.trivial_within_20mm,
        a.segmented_median_error_mm, a.segmented_within_20mm, a.jump_share,
        a.truth_jump_share);
    ASSERT_GT(a.visible_pixels, 100) << "obj " << a.obj_id;
    ASSERT_GT(a.segmented_pixels, 50) << "obj " << a.obj_id;
    // The speckle counts the neighbours on the visible surface (about two
    // pairs per pixel), and the rendered truth jumps only at the object's
    // own depth edges, a few of its pairs.
    EXPECT_GT(a.neighbour_pairs, a.visible_pixels) << "obj " << a.obj_id;
    EXPECT_LT(a.truth_jump_share, 0.1) << "obj " << a.obj_id;
    const double diameter_mm = dataset.models_info().at(a.obj_id).diameter_mm;
    // Floors, against trivial predictors on the same pixels; this
    // deterministic configuration measured IoU 0.63 / 0.47 (cat / driller)
    // against 0.021 / 0.056 for "every pixel is the object", and on
    // segmented pixels 0.39 / 0.13 within 2 cm against 0.063 / 0.015 for
    // "the box centre", with medians of 0.19 / 0.24 diameters.
    // - Segmentation well above trivial: 5x its IoU.
    EXPECT_GT(a.iou, 5.0 * a.trivial_iou) << "obj " << a.obj_id;
    // - Coordinates that locate the surface point, not just the object:
    //   3x the centre's share within 2 cm, a median below the centre's on
    //   all visible pixels, and a median under 0.3 diameters (the
    //   hypotheses' triplet check rejects pairs off by 5% of it; RANSAC
    //   needs only some pixels right) where the forest sees the object.
    EXPECT_GT(a.segmented_within_20mm, 3.0 * a.trivial_within_20mm)
        << "obj " << a.obj_id;
    EXPECT_LT(a.median_error_mm, a.trivial_median_error_mm)
        << "obj " << a.obj_id;
    EXPECT_LT(a.segmented_median_error_mm, 0.3 * diameter_mm)
        << "obj " << a.obj_id;
  }
}

TEST_F(ForestBopTest, NeighbourhoodConsensusSmoothsTheHeldOutPrediction) {
  const BopDataset dataset(*root_);
  Forest forest = *forest_;
  const std::vector<ObjectForestAccuracy> raw =
      EvaluateForest(forest, dataset, "test", 0, 3000, 2, false);
  NeighbourhoodConsensus consensus;
  consensus.radius_px = 1;
  consensus.inlier_mm = 30.0f;
  consensus.min_probability = 0.3f;
  forest.set_neighbourhood_consensus(consensus);
  const std::vector<ObjectForestAccuracy> filtered =
      EvaluateForest(forest, dataset, "test", 0, 3000, 2, false);
  ASSERT_EQ(raw.size(), filtered.size());
  for (size_t k = 0; k < raw.size(); ++k) {
    std::printf(
        "obj %d: IoU %.3f -> %.3f, within 2 cm %.3f -> %.3f, neighbours "
        "jumping %.3f -> %.3f\n",
        raw[k].obj_id, raw[k].iou, filtered[k].iou, raw[k].within_20mm,
        filtered[k].within_20mm, raw[k].jump_share, filtered[k].jump_share);
    // This deterministic configuration measured, cat / driller: IoU 0.63 ->
    // 0.75 / 0.47 -> 0.59, within 2 cm 0.35 -> 0.49 / 0.11 -> 0.16, and
    // neighbours jumping 0.77 -> 0.34 / 0.81 -> 0.58. The floors ask for
    // clear gains, a third to a half of those measured: the consensus must
    // segment better, put a tenth more pixels within 2 cm and remove a
    // seventh of the jumps.
    EXPECT_GT(filtered[k].iou, raw[k].iou + 0.03) << "obj " << raw[k].obj_id;
    EXPECT_GT(filtered[k].within_20mm, 1.1 * raw[k].within_20mm)
        << "obj " << raw[k].obj_id;
    EXPECT_LT(filtered[k].jump_share, 0.85 * raw[k].jump_share)
        << "obj " << raw[k].obj_id;
  }
}

}  // namespace
}  // namespace posesynth

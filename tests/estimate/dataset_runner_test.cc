// The frame loop of the estimating programs on the tiny dataset and forest
// of tiny_estimation_testing.h (1 scene x 2 images, the can once in each
// beside a distractor): which frames and instances a run visits, in which
// order and place, and its one error path.

#include "posesynth/estimate/dataset_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/core/error.h"
#include "tiny_estimation_testing.h"

namespace posesynth {
namespace {

constexpr int kObjId = testing::kTinyEstimationObjId;  // LM-O can

class DatasetRunnerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::TinyEstimationData());
    dataset_ = new BopDataset(*dir_ + "/dataset");
    forest_ = new Forest(Forest::Load(*dir_ + "/forest.bin"));
    models_ = new std::map<int, ObjectModel>();
    models_->emplace(kObjId, dataset_->LoadModel(kObjId));
  }
  // The tiny data are shared (read only): nothing to remove.

  static DatasetRunInputs Inputs(int num_threads) {
    DatasetRunInputs inputs;
    inputs.dataset = dataset_;
    inputs.split = "test";
    inputs.forest = forest_;
    inputs.models = models_;
    inputs.num_threads = num_threads;
    return inputs;
  }

  static inline std::string* dir_ = nullptr;
  static inline BopDataset* dataset_ = nullptr;
  static inline Forest* forest_ = nullptr;
  static inline std::map<int, ObjectModel>* models_ = nullptr;
};

TEST_F(DatasetRunnerTest, ListsTheSplitsFramesInOrderAndShardsThem) {
  const std::vector<FrameToRun> frames = ListFrames(*dataset_, "test");
  ASSERT_EQ(frames.size(), 2u);
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].index, static_cast<int64_t>(k));
    EXPECT_FALSE(frames[k].gt_indices.has_value());
  }
  EXPECT_EQ(frames[0].scene_id, frames[1].scene_id);
  EXPECT_LT(frames[0].im_id, frames[1].im_id);
  EXPECT_EQ(ListFrames(*dataset_, "test", 1).size(), 1u);

  // The shards, in order, concatenate to the list; each keeps its index.
  for (const int num_shards : {1, 2, 3}) {
    std::vector<int64_t> indices;
    for (int shard = 0; shard < num_shards; ++shard) {
      for (const FrameToRun& frame : ShardOfFrames(frames, shard, num_shards))
        indices.push_back(frame.index);
    }
    EXPECT_EQ(indices, (std::vector<int64_t>{0, 1})) << num_shards;
  }
  EXPECT_THROW(ShardOfFrames(frames, 2, 2), Error);
  EXPECT_THROW(ShardOfFrames(frames, -1, 2), Error);
  EXPECT_THROW(ShardOfFrames(frames, 0, 0), Error);
}

TEST_F(DatasetRunnerTest, SelectsTheObjectsInstancesUpToACount) {
  const std::vector<FrameToRun> frames = ListFrames(*dataset_, "test");
  const std::vector<FrameToRun> all =
      SelectInstances(*dataset_, "test", frames, {kObjId});
  ASSERT_EQ(all.size(), 2u);
  for (const FrameToRun& frame : all) {
    ASSERT_TRUE(frame.gt_indices.has_value());
    ASSERT_EQ(frame.gt_indices->size(), 1u);
    const Frame loaded =
        dataset_->LoadFrame("test", frame.scene_id, frame.im_id);
    EXPECT_EQ(loaded.gt.at(frame.gt_indices->front()).obj_id, kObjId);
  }
  const std::vector<FrameToRun> first =
      SelectInstances(*dataset_, "test", frames, {kObjId}, 1);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].index, 0);
  // An object in no frame selects none.
  EXPECT_TRUE(SelectInstances(*dataset_, "test", frames, {999}).empty());
}

TEST_F(DatasetRunnerTest, SelectsTheTargetsOfABopTargetsList) {
  const std::vector<FrameToRun> frames = ListFrames(*dataset_, "test");
  const std::vector<FrameToRun> all =
      SelectInstances(*dataset_, "test", frames, {kObjId});
  ASSERT_GE(all.size(), 2u);
  // The second frame's object only, and an object it lacks.
  const FrameToRun& second = all[1];
  const std::vector<FrameToRun> selected =
      SelectTargets(*dataset_, "test", frames,
                    {{second.scene_id, second.im_id, kObjId, 1},
                     {second.scene_id, second.im_id, 999, 1}},
                    "targets.json");
  ASSERT_EQ(selected.size(), 1u);
  EXPECT_EQ(selected[0].index, second.index);
  EXPECT_EQ(*selected[0].gt_indices, *second.gt_indices);
  // inst_count 0 asks for none.
  EXPECT_TRUE(SelectTargets(*dataset_, "test", frames,
                            {{second.scene_id, second.im_id, kObjId, 0}},
                            "targets.json")
                  .empty());
  try {
    SelectTargets(*dataset_, "test", frames, {{second.scene_id, 999999, 1, 1}},
                  "targets.json");
    FAIL() << "a target of a missing image was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("targets.json: image 999999"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(DatasetRunnerTest, HandsEachFrameOnceWithItsPredictionAndInstances) {
  const std::vector<FrameToRun> frames = ListFrames(*dataset_, "test");
  for (const int num_threads : {1, 2}) {
    std::mutex mutex;
    std::vector<size_t> positions;
    std::atomic<int> workers_made(0);
    RunFrames(Inputs(num_threads), frames, [&]() -> FrameWorker {
      ++workers_made;
      return [&](const PredictedFrame& predicted) {
        const FrameToRun& id = *predicted.id;
        EXPECT_EQ(&id, &frames[predicted.position]);
        EXPECT_EQ(predicted.frame->scene_id, id.scene_id);
        EXPECT_EQ(predicted.frame->im_id, id.im_id);
        EXPECT_GT(predicted.forest_s, 0.0);
        ASSERT_EQ(predicted.gt_indices.size(), 1u);
        const int g = predicted.gt_indices[0];
        EXPECT_EQ(predicted.frame->gt[g].obj_id, kObjId);
        const Observation observation = predicted.ObservationOf(g);
        EXPECT_EQ(observation.model, &models_->at(kObjId));
        EXPECT_EQ(observation.prediction,
                  &predicted.prediction->ForObject(kObjId));
        EXPECT_EQ(observation.depth_mm, &predicted.frame->depth_mm);
        EXPECT_EQ(observation.camera, &predicted.frame->camera);
        std::lock_guard<std::mutex> lock(mutex);
        positions.push_back(predicted.position);
      };
    });
    EXPECT_EQ(workers_made, num_threads);
    EXPECT_EQ(std::set<size_t>(positions.begin(), positions.end()),
              (std::set<size_t>{0, 1}));
    EXPECT_EQ(positions.size(), 2u);
  }
}

TEST_F(DatasetRunnerTest, TheFirstErrorStopsTheRunAndIsRethrown) {
  const std::vector<FrameToRun> frames = ListFrames(*dataset_, "test");
  std::atomic<int> frames_seen(0);
  EXPECT_THROW(RunFrames(Inputs(2), frames,
                         [&]() -> FrameWorker {
                           return [&](const PredictedFrame&) {
                             ++frames_seen;
                             throw std::runtime_error("worker failed");
                           };
                         }),
               std::runtime_error);
  EXPECT_GE(frames_seen, 1);
  // A selected instance that is not one of the run's objects is named.
  std::vector<FrameToRun> wrong = frames;
  wrong[0].gt_indices = std::vector<int>{7};
  try {
    RunFrames(Inputs(1), wrong,
              []() -> FrameWorker { return [](const PredictedFrame&) {}; });
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("instance 7"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(
      RunFrames(DatasetRunInputs(), frames,
                []() -> FrameWorker { return [](const PredictedFrame&) {}; }),
      Error);
}

}  // namespace
}  // namespace posesynth

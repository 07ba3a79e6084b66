// EstimateDataset on the tiny dataset and forest of tiny_estimation_testing.h
// (1 scene x 2 images, the can once in each): one result per instance with
// the image's time, the same estimates whatever the threads and shards, the
// hooks called per instance and per frame, and an estimator's error kept as
// the instance's failure.

#include "posesynth/estimate/dataset_estimation.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/brachmann_energy.h"
#include "tiny_estimation_testing.h"

namespace posesynth {
namespace {

constexpr int kObjId = testing::kTinyEstimationObjId;  // LM-O can

// An energy that cannot evaluate, as a broken energy file would.
class FailingEnergy : public Energy {
 public:
  double Evaluate(const Observation&, const Pose&) override {
    throw Error("energy unavailable");
  }
};

// Bit for bit the same rigid motion.
bool SamePose(const Pose& a, const Pose& b) {
  return a.BopRotation() == b.BopRotation() &&
         a.BopTranslationMm() == b.BopTranslationMm();
}

PoseEstimatorConfig SmallConfig() {
  PoseEstimatorConfig config;
  config.hypotheses.num_hypotheses = 32;
  config.refinement_scheme = "inlier";
  config.refinement.inlier_num_refined = 3;
  return config;
}

EstimatorThread BrachmannThread() {
  EstimatorThread thread;
  thread.energies.push_back(
      std::make_unique<BrachmannEnergy>(BrachmannEnergyConfig()));
  thread.estimator =
      std::make_unique<PoseEstimator>(SmallConfig(), *thread.energies.front());
  return thread;
}

class DatasetEstimationTest : public ::testing::Test {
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

TEST_F(DatasetEstimationTest, EstimatesEachInstanceWithItsImagesTime) {
  const std::vector<FrameToRun> frames = ListFrames(*dataset_, "test");
  std::atomic<int> instances_seen(0), frames_seen(0);
  const DatasetEstimates run =
      EstimateDataset(Inputs(1), frames, 3, [&]() -> EstimatorThread {
        EstimatorThread thread = BrachmannThread();
        thread.before_instance = [&](const GroundTruthInstance& truth) {
          EXPECT_EQ(truth.obj_id, kObjId);
          ++instances_seen;
        };
        thread.after_frame = [&](const Frame& frame,
                                 const std::vector<InstanceEstimate>& in) {
          ASSERT_EQ(in.size(), 1u);
          EXPECT_EQ(in[0].result.im_id, frame.im_id);
          ++frames_seen;
        };
        return thread;
      });
  EXPECT_EQ(instances_seen, 2);
  EXPECT_EQ(frames_seen, 2);
  ASSERT_EQ(run.instances.size(), 2u);
  EXPECT_TRUE(run.Failures().empty());
  const std::vector<PoseEstimate> results = run.Results();
  ASSERT_EQ(results.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const InstanceEstimate& instance = run.instances[k];
    const Frame frame =
        dataset_->LoadFrame("test", frames[k].scene_id, frames[k].im_id);
    EXPECT_TRUE(instance.estimated);
    EXPECT_EQ(instance.result.scene_id, frames[k].scene_id);
    EXPECT_EQ(instance.result.im_id, frames[k].im_id);
    EXPECT_EQ(instance.result.obj_id, kObjId);
    EXPECT_EQ(frame.gt.at(instance.gt_index).obj_id, kObjId);
    EXPECT_EQ(instance.stats.num_hypotheses, 32);
    // One instance per image: its time, the image's wall time, holds the
    // forest's and its own.
    EXPECT_GE(instance.result.time_s,
              instance.forest_s + instance.stats.total_s());
    EXPECT_GT(instance.forest_s, 0.0);
    EXPECT_TRUE(SamePose(results[k].pose, instance.result.pose));
  }
}

TEST_F(DatasetEstimationTest, SameEstimatesWhateverTheThreadsAndShards) {
  const std::vector<FrameToRun> frames = ListFrames(*dataset_, "test");
  const std::vector<PoseEstimate> one_thread =
      EstimateDataset(Inputs(1), frames, 3, BrachmannThread).Results();
  const std::vector<PoseEstimate> two_threads =
      EstimateDataset(Inputs(2), frames, 3, BrachmannThread).Results();
  std::vector<PoseEstimate> shards;
  for (int shard = 0; shard < 2; ++shard) {
    for (const PoseEstimate& estimate :
         EstimateDataset(Inputs(1), ShardOfFrames(frames, shard, 2), 3,
                         BrachmannThread)
             .Results()) {
      shards.push_back(estimate);
    }
  }
  ASSERT_EQ(one_thread.size(), 2u);
  ASSERT_EQ(two_threads.size(), 2u);
  ASSERT_EQ(shards.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(SamePose(two_threads[k].pose, one_thread[k].pose));
    EXPECT_TRUE(SamePose(shards[k].pose, one_thread[k].pose));
    EXPECT_EQ(shards[k].score, one_thread[k].score);
  }
  // Another seed draws other hypotheses.
  const std::vector<PoseEstimate> other_seed =
      EstimateDataset(Inputs(1), frames, 4, BrachmannThread).Results();
  ASSERT_EQ(other_seed.size(), 2u);
  EXPECT_FALSE(SamePose(other_seed[0].pose, one_thread[0].pose));
}

TEST_F(DatasetEstimationTest, AnEstimatorsErrorIsTheInstancesFailure) {
  const std::vector<FrameToRun> frames = ListFrames(*dataset_, "test");
  const DatasetEstimates run =
      EstimateDataset(Inputs(2), frames, 3, []() -> EstimatorThread {
        EstimatorThread thread;
        thread.energies.push_back(std::make_unique<FailingEnergy>());
        thread.estimator = std::make_unique<PoseEstimator>(
            SmallConfig(), *thread.energies.front());
        return thread;
      });
  ASSERT_EQ(run.instances.size(), 2u);
  EXPECT_TRUE(run.Results().empty());
  const std::vector<std::string> failures = run.Failures();
  ASSERT_EQ(failures.size(), 2u);
  EXPECT_NE(failures[0].find("object 5: energy unavailable"), std::string::npos)
      << failures[0];
  // A factory without an estimator is an error of the run.
  EXPECT_THROW(
      EstimateDataset(Inputs(1), frames, 3, []() { return EstimatorThread(); }),
      Error);
}

}  // namespace
}  // namespace posesynth

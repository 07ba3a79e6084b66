#include "posesynth/train/validation_set.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "../shared_test_data.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/energy/oracle_energy.h"
#include "posesynth/eval/pose_errors.h"

namespace posesynth {
namespace {

// The shared data of posesynth_train_cnn's tests (set-up test
// TestData.train_cnn_app): a test split of 24 images of lm_extra objects 4
// and 15 and a forest that knows both.
class ValidationSetTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string data = testing::SharedTestData("train_cnn_app");
    dataset_ = new BopDataset(data + "/dataset");
    forest_ = new Forest(Forest::Load(data + "/forest.bin"));
  }

  static std::vector<std::pair<int, int>> Ids(const ValidationSet& set) {
    std::vector<std::pair<int, int>> ids;
    for (const FrameToRun& frame : set.frames) {
      ids.push_back({frame.scene_id, frame.im_id});
    }
    return ids;
  }

  static inline BopDataset* dataset_ = nullptr;
  static inline Forest* forest_ = nullptr;
};

TEST_F(ValidationSetTest, DrawsFramesOnceFromTheSeedInSplitOrder) {
  Rng draw(7);
  const ValidationSet set = DrawValidationSet(*dataset_, "test", {4}, 5, draw);
  ASSERT_EQ(set.frames.size(), 5u);  // every table shows object 4
  size_t instances = 0;
  for (size_t f = 0; f < set.frames.size(); ++f) {
    const FrameToRun& frame = set.frames[f];
    if (f > 0) {
      EXPECT_LT(set.frames[f - 1].index, frame.index);
    }
    ASSERT_TRUE(frame.gt_indices);
    ASSERT_FALSE(frame.gt_indices->empty());
    const Frame loaded =
        dataset_->LoadFrame("test", frame.scene_id, frame.im_id);
    for (int g : *frame.gt_indices) EXPECT_EQ(loaded.gt[g].obj_id, 4);
    instances += frame.gt_indices->size();
  }
  EXPECT_EQ(set.num_instances, instances);
  EXPECT_EQ(set.evaluation.split, "test");
  EXPECT_EQ(set.evaluation.obj_ids, std::vector<int>{4});
  const std::vector<std::pair<int, int>> ids = Ids(set);
  const std::set<std::pair<int, int>> id_set(ids.begin(), ids.end());
  EXPECT_EQ(set.evaluation.images, id_set);
  // A draw, not the split's first frames; the same for the same seed and
  // another for another seed.
  std::vector<std::pair<int, int>> first;
  for (const FrameToRun& frame : ListFrames(*dataset_, "test", 5)) {
    first.push_back({frame.scene_id, frame.im_id});
  }
  EXPECT_NE(ids, first);
  Rng same(7), other(8);
  EXPECT_EQ(Ids(DrawValidationSet(*dataset_, "test", {4}, 5, same)), ids);
  EXPECT_NE(Ids(DrawValidationSet(*dataset_, "test", {4}, 5, other)), ids);
}

TEST_F(ValidationSetTest, NoCapDrawsEveryFrameShowingTheObjects) {
  Rng draw(7);
  const ValidationSet set =
      DrawValidationSet(*dataset_, "test", {4, 15}, 0, draw);
  const std::vector<FrameToRun> all = SelectInstances(
      *dataset_, "test", ListFrames(*dataset_, "test"), {4, 15});
  ASSERT_EQ(set.frames.size(), all.size());
  for (size_t f = 0; f < all.size(); ++f) {
    EXPECT_EQ(set.frames[f].index, all[f].index);
    EXPECT_EQ(*set.frames[f].gt_indices, *all[f].gt_indices);
  }
}

TEST_F(ValidationSetTest,
       NoDrawnImageShowingTheObjectsIsAnErrorNamingTheSplit) {
  Rng draw(7);
  try {
    DrawValidationSet(*dataset_, "test", {99}, 5, draw);
    FAIL() << "a validation set without instances";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              dataset_->root() +
                  "/test: no drawn image shows any of the validation objects");
  }
}

TEST_F(ValidationSetTest,
       AccuracyIsThePercentOfTheSetsInstancesEstimatedRight) {
  Rng draw(3);
  const ValidationSet set =
      DrawValidationSet(*dataset_, "test", {4, 15}, 4, draw);
  std::map<int, ObjectModel> models;
  std::map<int, std::unique_ptr<PoseErrors>> errors;
  for (int obj_id : {4, 15}) {
    models[obj_id] = dataset_->LoadModel(obj_id);
    errors[obj_id] =
        std::make_unique<PoseErrors>(dataset_->LoadEvalModel(obj_id));
  }
  DatasetRunInputs inputs;
  inputs.dataset = dataset_;
  inputs.split = "test";
  inputs.forest = forest_;
  inputs.models = &models;
  PoseEstimatorConfig config;
  config.hypotheses.num_hypotheses = 20;
  config.refinement_scheme = "none";
  // Brachmann's energy, and the oracle (the truth's error) that picks the
  // best of the same hypotheses: on each instance it is right wherever
  // Brachmann's pick is.
  const auto brachmann = [&]() {
    EstimatorThread thread;
    BrachmannEnergyConfig energy_config;
    energy_config.max_triangles = 3000;
    thread.energies.push_back(std::make_unique<BrachmannEnergy>(energy_config));
    thread.estimator =
        std::make_unique<PoseEstimator>(config, *thread.energies[0]);
    return thread;
  };
  const auto oracle = [&]() {
    EstimatorThread thread;
    auto energy = std::make_unique<OracleEnergy>();
    OracleEnergy* oracle_energy = energy.get();
    thread.energies.push_back(std::move(energy));
    thread.estimator =
        std::make_unique<PoseEstimator>(config, *thread.energies[0]);
    thread.before_instance = [&errors,
                              oracle_energy](const GroundTruthInstance& gt) {
      oracle_energy->SetTruth(errors.at(gt.obj_id).get(), gt.pose);
    };
    return thread;
  };
  const Validation by_brachmann = ValidateOnSet(inputs, set, 11, brachmann);
  const Validation by_oracle = ValidateOnSet(inputs, set, 11, oracle);
  for (const Validation& v : {by_brachmann, by_oracle}) {
    EXPECT_EQ(v.instances, static_cast<int>(set.num_instances));
    const double correct = v.accuracy_percent * v.instances / 100.0;
    EXPECT_NEAR(correct, std::round(correct), 1e-9);
  }
  EXPECT_GE(by_oracle.accuracy_percent, by_brachmann.accuracy_percent);
  EXPECT_GT(by_oracle.accuracy_percent, 0.0);
  // The same seed, the same hypotheses and accuracy.
  EXPECT_EQ(ValidateOnSet(inputs, set, 11, brachmann).accuracy_percent,
            by_brachmann.accuracy_percent);
}

}  // namespace
}  // namespace posesynth

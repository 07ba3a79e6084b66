#include "posesynth/train/training_object.h"

#include <gtest/gtest.h>

#include "../shared_test_data.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// The shared dataset of posesynth_train_cnn's tests (set-up test
// TestData.train_cnn_app): lm_extra objects 4 and 15.
BopDataset TrainCnnDataset() {
  return BopDataset(testing::SharedTestData("train_cnn_app") + "/dataset");
}

TEST(TrainingObjectTest, LoadsTheModelAndTheJudgeOfEachObject) {
  const BopDataset dataset = TrainCnnDataset();
  const std::map<int, TrainingObject> objects =
      LoadTrainingObjects(dataset, {15, 4}, "cnn_train_obj_ids");
  ASSERT_EQ(objects.size(), 2u);
  for (const int obj_id : {4, 15}) {
    SCOPED_TRACE(obj_id);
    const TrainingObject& object = objects.at(obj_id);
    EXPECT_EQ(object.obj_id, obj_id);
    EXPECT_EQ(object.model.obj_id, obj_id);
    EXPECT_FALSE(object.model.mesh.vertices_mm.empty());
    ASSERT_TRUE(object.errors);
    // The judge is the criterion of Sec. 4.1: a pose off by a tenth of the
    // diameter is wrong, one off by a hundredth is correct.
    const double diameter_mm = object.model.info.diameter_mm;
    const Pose truth(Eigen::Matrix3d::Identity(),
                     Eigen::Vector3d(0.0, 0.0, 600.0));
    const Pose near(Eigen::Matrix3d::Identity(),
                    Eigen::Vector3d(0.01 * diameter_mm, 0.0, 600.0));
    const Pose far(Eigen::Matrix3d::Identity(),
                   Eigen::Vector3d(0.11 * diameter_mm, 0.0, 600.0));
    EXPECT_TRUE(object.errors->IsCorrect(near, truth));
    EXPECT_FALSE(object.errors->IsCorrect(far, truth));
  }
}

TEST(TrainingObjectTest, NoObjectIsAnErrorNamingTheSetting) {
  try {
    LoadTrainingObjects(TrainCnnDataset(), {}, "cnn_val_obj_ids");
    FAIL() << "an empty object list loaded";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--cnn_val_obj_ids names no object");
  }
}

TEST(TrainingObjectTest, AnObjectWithoutModelIsAnError) {
  EXPECT_THROW(
      LoadTrainingObjects(TrainCnnDataset(), {4, 99}, "cnn_train_obj_ids"),
      Error);
}

}  // namespace
}  // namespace posesynth

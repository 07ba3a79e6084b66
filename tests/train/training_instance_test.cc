#include "posesynth/train/training_instance.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "../shared_test_data.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/shifted_depth.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/dataset_runner.h"

namespace posesynth {
namespace {

// The shared data of posesynth_train_cnn's tests (set-up test
// TestData.train_cnn_app): a test split of lm_extra objects 4 and 15 and a
// forest that knows both.
class TrainingInstanceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string data = testing::SharedTestData("train_cnn_app");
    dataset_ = new BopDataset(data + "/dataset");
    forest_ = new Forest(Forest::Load(data + "/forest.bin"));
  }

  static std::vector<TrainingInstance> Load(
      const std::map<int, TrainingObject>& objects, int max_images = 0) {
    return LoadTrainingInstances(*dataset_, "test", max_images, objects,
                                 *forest_, "", "cnn_train_max_images");
  }

  static inline BopDataset* dataset_ = nullptr;
  static inline Forest* forest_ = nullptr;
};

bool SamePose(const Pose& a, const Pose& b) {
  return a.rotation() == b.rotation() &&
         a.translation_mm() == b.translation_mm();
}

TEST_F(TrainingInstanceTest,
       FirstInstanceOfEachObjectPerFrameWithItsPrediction) {
  const std::map<int, TrainingObject> objects =
      LoadTrainingObjects(*dataset_, {15}, "cnn_train_obj_ids");
  const std::vector<TrainingInstance> instances = Load(objects);
  // One instance per frame that shows object 15: its first one.
  std::vector<Pose> expected;
  for (const FrameToRun& id : ListFrames(*dataset_, "test")) {
    for (const GroundTruthInstance& gt :
         dataset_->LoadFrame("test", id.scene_id, id.im_id).gt) {
      if (gt.obj_id == 15) {
        expected.push_back(gt.pose);
        break;
      }
    }
  }
  ASSERT_GT(expected.size(), 1u);
  ASSERT_EQ(instances.size(), expected.size());
  for (size_t i = 0; i < instances.size(); ++i) {
    SCOPED_TRACE(i);
    const TrainingInstance& instance = instances[i];
    EXPECT_TRUE(SamePose(instance.truth, expected[i]));
    EXPECT_EQ(instance.object, &objects.at(15));
    ASSERT_TRUE(instance.frame);
    const TrainingFrame& frame = *instance.frame;
    // The prediction keeps the set's object only (the forest knows 4 too).
    ASSERT_EQ(frame.prediction.objects.size(), 1u);
    EXPECT_EQ(frame.prediction.objects[0].obj_id, 15);
    EXPECT_EQ(instance.observation.camera, &frame.frame.camera);
    EXPECT_EQ(instance.observation.depth_mm, &frame.frame.depth_mm);
    EXPECT_EQ(instance.observation.prediction, &frame.prediction.objects[0]);
    EXPECT_EQ(instance.observation.model, &objects.at(15).model);
  }
  // The prediction is the forest's on the frame.
  const Frame& frame = instances[0].frame->frame;
  const ForestPrediction fresh = forest_->Predict(frame.rgb, frame.depth_mm);
  EXPECT_EQ(
      cv::norm(fresh.ForObject(15).probability,
               instances[0].observation.prediction->probability, cv::NORM_INF),
      0.0);
}

TEST_F(TrainingInstanceTest,
       InstancesOfOneFrameShareItAndFollowItsGroundTruth) {
  const std::map<int, TrainingObject> objects =
      LoadTrainingObjects(*dataset_, {4, 15}, "cnn_train_obj_ids");
  const std::vector<TrainingInstance> instances = Load(objects, 2);
  // Two frames, each showing both objects (every table holds both).
  ASSERT_EQ(instances.size(), 4u);
  const std::vector<FrameToRun> ids = ListFrames(*dataset_, "test", 2);
  for (size_t f = 0; f < 2; ++f) {
    const TrainingInstance& a = instances[2 * f];
    const TrainingInstance& b = instances[2 * f + 1];
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_EQ(a.frame->frame.scene_id, ids[f].scene_id);
    EXPECT_EQ(a.frame->frame.im_id, ids[f].im_id);
    EXPECT_EQ(a.frame->prediction.objects.size(), 2u);
    // In scene_gt order: the first annotated of the two comes first.
    int first = -1;
    for (const GroundTruthInstance& gt : a.frame->frame.gt) {
      if (gt.obj_id == 4 || gt.obj_id == 15) {
        first = gt.obj_id;
        break;
      }
    }
    EXPECT_EQ(a.object->obj_id, first);
    EXPECT_NE(b.object->obj_id, first);
  }
}

TEST_F(TrainingInstanceTest, NoImageShowingTheObjectsIsAnErrorNamingTheSplit) {
  std::map<int, TrainingObject> objects;
  objects[99].obj_id = 99;
  try {
    Load(objects);
    FAIL() << "instances of an object that no image shows";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              dataset_->root() + "/test: no image shows any of the objects");
  }
}

TEST_F(TrainingInstanceTest, ProbabilityDropoutZeroesAShareOfEachOwnCopy) {
  const std::map<int, TrainingObject> objects =
      LoadTrainingObjects(*dataset_, {4, 15}, "cnn_train_obj_ids");
  std::vector<TrainingInstance> instances = Load(objects);
  ASSERT_GT(instances.size(), 2u);
  const auto zero_share = [](const cv::Mat& probability) {
    return 1.0 - static_cast<double>(cv::countNonZero(probability)) /
                     probability.total();
  };
  std::vector<const ObjectPrediction*> frames;
  std::vector<double> before;
  for (const TrainingInstance& instance : instances) {
    frames.push_back(instance.observation.prediction);
    before.push_back(zero_share(instance.observation.prediction->probability));
  }
  // No share: nothing changes.
  DropProbabilityPixels(instances, 0.0, 5);
  for (size_t i = 0; i < instances.size(); ++i) {
    EXPECT_EQ(instances[i].observation.prediction, frames[i]);
    EXPECT_EQ(instances[i].own_prediction, nullptr);
  }
  std::vector<TrainingInstance> again = instances;
  DropProbabilityPixels(instances, 0.8, 5);
  DropProbabilityPixels(again, 0.8, 5);
  double spread_low = 1.0, spread_high = 0.0;
  for (size_t i = 0; i < instances.size(); ++i) {
    const ObjectPrediction& own = *instances[i].observation.prediction;
    ASSERT_EQ(&own, instances[i].own_prediction.get());
    // The frame's prediction is left as it was.
    EXPECT_DOUBLE_EQ(zero_share(frames[i]->probability), before[i]);
    // Zeros only added, each pixel otherwise the frame's, the trees' kept.
    cv::Mat kept;
    cv::compare(own.probability, frames[i]->probability, kept, cv::CMP_EQ);
    cv::Mat zeroed;
    cv::compare(own.probability, 0.0f, zeroed, cv::CMP_EQ);
    EXPECT_EQ(cv::countNonZero(kept | zeroed), static_cast<int>(kept.total()));
    EXPECT_EQ(own.tree_probability[0].data,
              frames[i]->tree_probability[0].data);
    const double added = zero_share(own.probability) - before[i];
    EXPECT_GE(added, 0.0);
    EXPECT_LE(added, 0.8);
    spread_low = std::min(spread_low, added);
    spread_high = std::max(spread_high, added);
    // The same seed, the same pixels.
    cv::Mat same;
    cv::compare(own.probability, again[i].observation.prediction->probability,
                same, cv::CMP_EQ);
    EXPECT_EQ(cv::countNonZero(same), static_cast<int>(same.total()));
  }
  // Each instance draws its own share.
  EXPECT_GT(spread_high - spread_low, 0.05);
  EXPECT_THROW(DropProbabilityPixels(instances, 1.5, 5), Error);
}

TEST_F(TrainingInstanceTest, ExamplesMakeTheEnergysInputsAndItsFixedTerm) {
  const std::map<int, TrainingObject> objects =
      LoadTrainingObjects(*dataset_, {15}, "cnn_train_obj_ids");
  const std::vector<TrainingInstance> instances = Load(objects, 3);
  CnnArchitecture architecture;
  architecture.input_size_px = 16;
  architecture.conv1 = 4;
  architecture.conv2 = 4;
  architecture.conv3 = 4;
  architecture.conv4 = 6;
  architecture.fc1 = 6;
  architecture.fc2 = 6;
  Rng init(1);
  auto network = std::make_shared<EnergyNetwork>(architecture, init);
  network->SetBrachmannWeight(0.5);
  CnnEnergyConfig config;
  config.max_triangles = 3000;
  config.brachmann.max_triangles = 3000;
  CnnEnergy energy(network, config);

  const std::vector<TrainingExample> paper =
      MakeTrainingExamples(instances, energy, false);
  const std::vector<TrainingExample> residual =
      MakeTrainingExamples(instances, energy, true);
  ASSERT_EQ(paper.size(), instances.size());
  ASSERT_EQ(residual.size(), instances.size());
  for (size_t i = 0; i < instances.size(); ++i) {
    SCOPED_TRACE(i);
    const Pose& truth = instances[i].truth;
    const std::vector<Pose> poses = {
        truth, Pose(truth.rotation(),
                    truth.translation_mm() + Eigen::Vector3d(20.0, 0.0, 0.0))};
    EXPECT_TRUE(SamePose(paper[i].ground_truth, truth));
    // The ranking term's pixel scale is the Ceres stage's at the truth.
    EXPECT_EQ(
        paper[i].pixel_tangent_steps,
        PixelScaleTangentSteps(*instances[i].observation.camera, truth,
                               instances[i].object->model.info.diameter_mm));
    EXPECT_EQ(paper[i].make_input(poses).values,
              energy.MakeInput(instances[i].observation, poses).values);
    // The observation moved along the rays: the energy's input on the
    // shifted depth, the own input at no shift.
    ASSERT_TRUE(paper[i].make_shifted_input);
    EXPECT_EQ(paper[i].make_shifted_input(poses, 0.0).values,
              paper[i].make_input(poses).values);
    const cv::Mat depth =
        ShiftedDepth(*instances[i].observation.depth_mm, 25.0);
    Observation shifted = instances[i].observation;
    shifted.depth_mm = &depth;
    EXPECT_EQ(paper[i].make_shifted_input(poses, 25.0).values,
              energy.MakeInput(shifted, poses).values);
    EXPECT_NE(paper[i].make_shifted_input(poses, 25.0).values,
              paper[i].make_input(poses).values);
    EXPECT_FALSE(paper[i].fixed_energy);
    ASSERT_TRUE(residual[i].fixed_energy);
    const std::vector<double> fixed = residual[i].fixed_energy(poses);
    EXPECT_EQ(fixed, energy.BrachmannTerm(instances[i].observation, poses));
    // alpha E_B: lower at the truth than 2 cm beside it.
    ASSERT_EQ(fixed.size(), 2u);
    EXPECT_LT(fixed[0], fixed[1]);
  }
}

}  // namespace
}  // namespace posesynth

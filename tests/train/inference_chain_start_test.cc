#include "posesynth/train/inference_chain_start.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "../shared_test_data.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/train/training_object.h"

namespace posesynth {
namespace {

bool SamePose(const Pose& a, const Pose& b) {
  return a.rotation() == b.rotation() &&
         a.translation_mm() == b.translation_mm();
}

Pose Shifted(const Pose& pose, double x_mm) {
  return Pose(pose.rotation(),
              pose.translation_mm() + Eigen::Vector3d(x_mm, 0.0, 0.0));
}

// The shared data of posesynth_train_cnn's tests (set-up test
// TestData.train_cnn_app): instances of lm_extra 15 with the forest's
// predictions, and an estimator with Brachmann's energy, cut to 20
// hypotheses and 3 refined.
class InferenceChainStartTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string data = testing::SharedTestData("train_cnn_app");
    dataset_ = new BopDataset(data + "/dataset");
    forest_ = new Forest(Forest::Load(data + "/forest.bin"));
    objects_ = new std::map<int, TrainingObject>(
        LoadTrainingObjects(*dataset_, {15}, "cnn_train_obj_ids"));
    instances_ = new std::vector<TrainingInstance>(LoadTrainingInstances(
        *dataset_, "test", 3, *objects_, *forest_, "", "cnn_train_max_images"));
    BrachmannEnergyConfig energy_config;
    energy_config.max_triangles = 3000;
    energy_ = new BrachmannEnergy(energy_config);
    PoseEstimatorConfig config;
    config.hypotheses.num_hypotheses = 20;
    config.refinement.inlier_num_refined = 3;
    config.refinement.inlier_max_triangles = 3000;
    estimator_ = new PoseEstimator(config, *energy_);
  }

  static const PoseErrors& Errors() { return *objects_->at(15).errors; }

  static inline BopDataset* dataset_ = nullptr;
  static inline Forest* forest_ = nullptr;
  static inline std::map<int, TrainingObject>* objects_ = nullptr;
  static inline std::vector<TrainingInstance>* instances_ = nullptr;
  static inline BrachmannEnergy* energy_ = nullptr;
  static inline PoseEstimator* estimator_ = nullptr;
};

TEST_F(InferenceChainStartTest,
       CandidatesGoWhereTheCriterionPutsThemUpToTheirCounts) {
  const Pose truth = (*instances_)[0].truth;
  const double diameter_mm = objects_->at(15).model.info.diameter_mm;
  const Pose right_a = Shifted(truth, 0.01 * diameter_mm);
  const Pose right_b = Shifted(truth, 0.02 * diameter_mm);
  const Pose wrong_a = Shifted(truth, 0.5 * diameter_mm);
  const Pose wrong_b = Shifted(truth, 0.6 * diameter_mm);
  const Pose wrong_c = Shifted(truth, 0.7 * diameter_mm);
  MaximumLikelihoodTrainer::ChainStart start{truth, {}, {}};
  for (const Pose& pose : {wrong_a, right_a, wrong_b, right_b, wrong_c}) {
    AddSearchCandidate(pose, truth, Errors(), 2, 1, &start);
  }
  // The first two wrong ones and the first right one, in the order given.
  ASSERT_EQ(start.wrong_candidates.size(), 2u);
  EXPECT_TRUE(SamePose(start.wrong_candidates[0], wrong_a));
  EXPECT_TRUE(SamePose(start.wrong_candidates[1], wrong_b));
  ASSERT_EQ(start.right_candidates.size(), 1u);
  EXPECT_TRUE(SamePose(start.right_candidates[0], right_a));
  EXPECT_TRUE(SamePose(start.pose, truth));
}

TEST_F(InferenceChainStartTest,
       ChainStartsAtTheRefinedEstimateWithTheSearchsPoses) {
  constexpr size_t kWrong = 4, kRight = 2;
  InferenceChainStarts starts(*estimator_, *instances_, kWrong, kRight);
  for (int example = 0; example < static_cast<int>(instances_->size());
       ++example) {
    SCOPED_TRACE(example);
    const TrainingInstance& instance = (*instances_)[example];
    Rng rng(5 + example), same(5 + example);
    const MaximumLikelihoodTrainer::ChainStart start =
        starts.Start(example, rng);
    // The inference with the same random numbers.
    const std::vector<ScoredPose> hypotheses =
        estimator_->ScoredHypotheses(instance.observation, same);
    ASSERT_FALSE(hypotheses.empty());
    const Pose estimate =
        estimator_->Refine(instance.observation, hypotheses, same).pose;
    EXPECT_TRUE(SamePose(start.pose, estimate));
    // The search's poses, the estimate first, then the hypotheses lowest
    // energy first: the first kWrong wrong and kRight correct of them.
    std::vector<Pose> wrong, right;
    std::vector<Pose> search = {estimate};
    for (const ScoredPose& h : hypotheses) search.push_back(h.pose);
    for (const Pose& pose : search) {
      if (Errors().IsCorrect(pose, instance.truth)) {
        if (right.size() < kRight) right.push_back(pose);
      } else if (wrong.size() < kWrong) {
        wrong.push_back(pose);
      }
    }
    ASSERT_EQ(start.wrong_candidates.size(), wrong.size());
    for (size_t i = 0; i < wrong.size(); ++i) {
      EXPECT_TRUE(SamePose(start.wrong_candidates[i], wrong[i])) << i;
    }
    ASSERT_EQ(start.right_candidates.size(), right.size());
    for (size_t i = 0; i < right.size(); ++i) {
      EXPECT_TRUE(SamePose(start.right_candidates[i], right[i])) << i;
    }
    // 20 hypotheses of a forest trained on 24 images: some are wrong.
    EXPECT_FALSE(start.wrong_candidates.empty());
  }
  EXPECT_EQ(starts.num_started_at_truth(), 0);

  // Without candidates wanted, the start is the same estimate alone; the
  // trainer's initializer is Start.
  InferenceChainStarts plain(*estimator_, *instances_, 0, 0);
  Rng rng(5), same(5);
  const MaximumLikelihoodTrainer::ChainStart start =
      plain.Initializer()(0, rng);
  EXPECT_TRUE(SamePose(start.pose, starts.Start(0, same).pose));
  EXPECT_TRUE(start.wrong_candidates.empty());
  EXPECT_TRUE(start.right_candidates.empty());
}

TEST_F(InferenceChainStartTest, ImageWithoutHypothesisStartsAtTheTruth) {
  // The forest sees the object nowhere: no pixel to draw a triplet from.
  const TrainingInstance& seen = (*instances_)[0];
  const ObjectPrediction& prediction = *seen.observation.prediction;
  ObjectPrediction blind = prediction;
  blind.probability = cv::Mat::zeros(prediction.probability.size(), CV_32FC1);
  for (cv::Mat& p : blind.tree_probability) {
    p = cv::Mat::zeros(p.size(), CV_32FC1);
  }
  std::vector<TrainingInstance> instances = {seen};
  instances[0].observation.prediction = &blind;
  InferenceChainStarts starts(*estimator_, instances, 4, 2);
  Rng rng(5);
  const MaximumLikelihoodTrainer::ChainStart start = starts.Start(0, rng);
  EXPECT_TRUE(SamePose(start.pose, seen.truth));
  EXPECT_TRUE(start.wrong_candidates.empty());
  EXPECT_TRUE(start.right_candidates.empty());
  EXPECT_EQ(starts.num_started_at_truth(), 1);
}

}  // namespace
}  // namespace posesynth

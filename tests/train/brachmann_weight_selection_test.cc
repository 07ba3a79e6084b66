// The choice of alpha in E = alpha E_B + f after training: the best of the
// candidates by validation accuracy (the first of equals, never one without
// instances), each candidate scored by the inference of its own residual
// energy (alpha 0: f alone; a huge alpha: Brachmann's energy's choices), on
// the tiny dataset and forest of the train_cnn_app test data with a tiny
// random network; bad weights are refused before any estimate.

#include "posesynth/train/brachmann_weight_selection.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "../shared_test_data.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"
#include "posesynth/core/rng.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/estimate/dataset_estimation.h"
#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

BrachmannWeightScore Score(double weight, int correct, int instances) {
  BrachmannWeightScore score;
  score.brachmann_weight = weight;
  score.summary.all_instances.num_correct = correct;
  score.summary.all_instances.num_instances = instances;
  return score;
}

TEST(BestBrachmannWeightTest, HighestAccuracyTheFirstOfEquals) {
  EXPECT_EQ(BestBrachmannWeight(
                {Score(0, 3, 10), Score(30, 5, 10), Score(100, 4, 10)}),
            1u);
  EXPECT_EQ(BestBrachmannWeight({Score(0, 5, 10), Score(30, 5, 10)}), 0u);
  EXPECT_EQ(BestBrachmannWeight({Score(0, 0, 0), Score(30, 0, 10)}), 1u);
  EXPECT_THROW(BestBrachmannWeight({}), Error);
}

TEST(BestBrachmannWeightTest, TableMarksTheBestAndCsvHasARowPerWeight) {
  const std::vector<BrachmannWeightScore> scores = {Score(0, 3, 10),
                                                    Score(30, 5, 10)};
  const std::string table = BrachmannWeightTable(scores);
  EXPECT_NE(table.find("30        5         10      50.00  <- best"),
            std::string::npos)
      << table;
  EXPECT_EQ(BrachmannWeightCsv(scores),
            "brachmann_weight,correct,instances,accuracy_percent\n"
            "0,3,10,30\n30,5,10,50\n");
}

class ScoreBrachmannWeightsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ConfigureAllocatorForTorch(1);
    const std::string data = testing::SharedTestData("train_cnn_app");
    dataset_ = new BopDataset(data + "/dataset");
    forest_ = new Forest(Forest::Load(data + "/forest.bin"));
    models_ = new std::map<int, ObjectModel>();
    for (int obj_id : {4, 15})
      models_->emplace(obj_id, dataset_->LoadModel(obj_id));
    weights_path_ = new std::string(
        (fs::temp_directory_path() /
         ("brachmann_weight_selection_" + std::to_string(getpid()) + ".pscnn"))
            .string());
    CnnArchitecture architecture;
    architecture.input_size_px = 24;
    architecture.conv1 = architecture.conv2 = architecture.conv3 = 3;
    architecture.conv4 = architecture.fc1 = architecture.fc2 = 4;
    Rng rng(5);
    EnergyNetwork(architecture, rng).Save(*weights_path_);
  }
  static void TearDownTestSuite() { fs::remove(*weights_path_); }

  static BrachmannWeightValidation Validation() {
    BrachmannWeightValidation validation;
    validation.inputs.dataset = dataset_;
    validation.inputs.split = "test";
    validation.inputs.forest = forest_;
    validation.inputs.models = models_;
    validation.frames = ListFrames(*dataset_, "test", 6);
    validation.seed = 3;
    validation.estimator.hypotheses.num_hypotheses = 16;
    validation.estimator.refinement.inlier_num_refined = 2;
    validation.estimator.refinement.inlier_max_steps = 5;
    validation.energies.brachmann.max_triangles = 2000;
    validation.energies.cnn.weights_path = *weights_path_;
    validation.energies.cnn.max_triangles = 2000;
    validation.energies.cnn.brachmann = validation.energies.brachmann;
    validation.evaluation.split = "test";
    for (const FrameToRun& frame : validation.frames) {
      validation.evaluation.images.insert({frame.scene_id, frame.im_id});
    }
    return validation;
  }

  // The accuracy of the inference with `energy` on the validation frames.
  static AccuracyCount Accuracy(
      const std::function<std::unique_ptr<Energy>()>& make_energy) {
    const BrachmannWeightValidation validation = Validation();
    const DatasetEstimates estimates = EstimateDataset(
        validation.inputs, validation.frames, validation.seed, [&]() {
          EstimatorThread thread;
          thread.energies.push_back(make_energy());
          thread.estimator = std::make_unique<PoseEstimator>(
              validation.estimator, *thread.energies.front());
          return thread;
        });
    return Summarize(EvaluatePoseEstimates(*dataset_, estimates.Results(),
                                           validation.evaluation))
        .all_instances;
  }

  static inline BopDataset* dataset_ = nullptr;
  static inline Forest* forest_ = nullptr;
  static inline std::map<int, ObjectModel>* models_ = nullptr;
  static inline std::string* weights_path_ = nullptr;
};

TEST_F(ScoreBrachmannWeightsTest, EachWeightScoresItsOwnResidualEnergy) {
  const BrachmannWeightValidation validation = Validation();
  const AccuracyCount f_alone = Accuracy([&] {
    return std::make_unique<CnnEnergy>(
        std::make_shared<EnergyNetwork>(EnergyNetwork::Load(*weights_path_)),
        validation.energies.cnn);
  });
  const AccuracyCount brachmann = Accuracy([&] {
    return std::make_unique<BrachmannEnergy>(validation.energies.brachmann);
  });
  // The two energies must disagree for the test to tell the weights apart.
  ASSERT_GT(f_alone.num_instances, 0);
  ASSERT_NE(f_alone.num_correct, brachmann.num_correct);

  const std::vector<BrachmannWeightScore> scores =
      ScoreBrachmannWeights({0.0, 1e9}, validation);
  ASSERT_EQ(scores.size(), 2u);
  EXPECT_EQ(scores[0].brachmann_weight, 0.0);
  EXPECT_EQ(scores[1].brachmann_weight, 1e9);
  EXPECT_EQ(scores[0].summary.all_instances.num_instances,
            f_alone.num_instances);
  EXPECT_EQ(scores[0].summary.all_instances.num_correct, f_alone.num_correct);
  EXPECT_EQ(scores[1].summary.all_instances.num_correct, brachmann.num_correct);
}

TEST_F(ScoreBrachmannWeightsTest, BadWeightsAndFilesAreRefusedFirst) {
  BrachmannWeightValidation validation = Validation();
  EXPECT_THROW(ScoreBrachmannWeights({1.0, -3.0}, validation), Error);
  EXPECT_THROW(ScoreBrachmannWeights({std::nan("")}, validation), Error);
  validation.energies.cnn.weights_path = "/nonexistent/f.pscnn";
  try {
    ScoreBrachmannWeights({1.0}, validation);
    ADD_FAILURE() << "a missing weights file was not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/f.pscnn"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace posesynth

// The test that fails when learning fails (docs/cnn_energy.md): the CNN
// energy on rendered frames of LM-O models, trained by maximum likelihood
// with the trainer and the energy posesynth_train_cnn uses, must rank the
// truth of held-out frames below wrong poses more often than the same
// network at its initial weights, and widen the gap between them.
//
// Frames: testing::MakeSyntheticFrame (a model in front of a wall, Gaussian
// depth noise, a forest prediction that is exact on the visible pixels but
// for a share of outlier coordinates), some with an occluder. Inference is
// stood in for by the lowest energy of a fixed set of candidate poses: one
// near the truth, the others 20-45 degrees and 20-60 mm away.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "../energy/synthetic_frame_testing.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/se3.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/train/maximum_likelihood_trainer.h"

namespace posesynth {
namespace {

constexpr int kWrongPerFrame = 9;

struct LabelledFrame {
  testing::SyntheticFrame frame;
  std::vector<Pose> wrong;  // fixed wrong poses of this frame
  Pose near_truth;          // a correct pose a few mm and degrees off
};

std::vector<LabelledFrame> MakeFrames(const std::vector<int>& obj_ids,
                                      uint64_t seed) {
  std::vector<LabelledFrame> frames;
  Rng rng(seed);
  for (size_t i = 0; i < obj_ids.size(); ++i) {
    testing::SyntheticFrameOptions options;
    options.obj_id = obj_ids[i];
    options.occluder_obj_id = i % 2 == 0 ? 0 : (obj_ids[i] == 6 ? 8 : 6);
    options.outlier_fraction = 0.3;
    options.seed = seed + i;
    const Pose truth(
        SO3Exp(Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian())),
        Eigen::Vector3d(rng.Uniform(-40, 40), rng.Uniform(-30, 30),
                        rng.Uniform(600, 800)));
    LabelledFrame labelled{testing::MakeSyntheticFrame(options, truth),
                           {},
                           testing::PerturbedPose(truth, 2.0, 3.0, &rng)};
    for (int k = 0; k < kWrongPerFrame; ++k) {
      labelled.wrong.push_back(testing::PerturbedPose(
          truth, rng.Uniform(20, 45), rng.Uniform(20, 60), &rng));
    }
    frames.push_back(std::move(labelled));
  }
  return frames;
}

// Over held-out frames: the share of (frame, wrong pose) pairs where the
// truth has the lower energy, and the mean of E(wrong) - E(truth) in units
// of the energies' spread over all poses (so that a network that merely
// scales its output does not widen it).
struct Ranking {
  double truth_below_wrong = 0.0;
  double normalised_gap = 0.0;
};

Ranking Rank(CnnEnergy& energy, std::vector<LabelledFrame>& frames) {
  Ranking ranking;
  std::vector<double> all;
  double gap = 0.0;
  for (LabelledFrame& labelled : frames) {
    std::vector<Pose> poses = {labelled.frame.truth};
    poses.insert(poses.end(), labelled.wrong.begin(), labelled.wrong.end());
    const std::vector<double> e =
        energy.EvaluateBatch(labelled.frame.observation(), poses);
    for (int k = 1; k <= kWrongPerFrame; ++k) {
      ranking.truth_below_wrong += e[k] > e[0];
      gap += e[k] - e[0];
    }
    all.insert(all.end(), e.begin(), e.end());
  }
  double mean = 0.0, variance = 0.0;
  for (double v : all) mean += v / all.size();
  for (double v : all) variance += (v - mean) * (v - mean) / all.size();
  const double pairs = static_cast<double>(frames.size()) * kWrongPerFrame;
  ranking.truth_below_wrong /= pairs;
  ranking.normalised_gap = gap / pairs / std::sqrt(variance + 1e-12);
  return ranking;
}

// How the network is fed and stepped: the paper's (raw millimetres, plain
// SGD) or posesynth's (configs/*.flags).
struct LearningSetup {
  double depth_clip_diameters;
  StepRule step_rule;
  double rate_scale;
  GlobalPool global_pool = GlobalPool::kMax;
};

struct Learning {
  Ranking before, after;
  // What the test asks of learning: the held-out ranking up by 0.1 and the
  // gap by 0.3 spreads (measured for posesynth's setup: 0.625 -> 0.792 and
  // 0.53 -> 1.04 spreads; for the paper's: 0.583 -> 0.611, 0.49 -> 0.36).
  bool learned() const {
    return after.truth_below_wrong > before.truth_below_wrong + 0.1 &&
           after.normalised_gap > before.normalised_gap + 0.3;
  }
};

// 60 maximum-likelihood steps on 6 frames; the ranking on 8 others before
// and after.
Learning TrainAndRank(const LearningSetup& setup) {
  std::vector<LabelledFrame> training = MakeFrames({1, 5, 6, 8, 9, 12}, 10);
  std::vector<LabelledFrame> held_out =
      MakeFrames({1, 5, 6, 8, 9, 12, 1, 6}, 50);

  CnnArchitecture architecture;
  architecture.input_size_px = 24;
  architecture.conv1 = 8;
  architecture.conv2 = 8;
  architecture.conv3 = 8;
  architecture.conv4 = 16;
  architecture.fc1 = 16;
  architecture.fc2 = 16;
  architecture.global_pool = setup.global_pool;
  Rng init(3);
  auto network = std::make_shared<EnergyNetwork>(architecture, init);
  network->ScaleOutputLayer(1000.0);  // Sec. 4.2
  CnnInputEncoding encoding;
  encoding.depth_clip_diameters = setup.depth_clip_diameters;
  network->SetInputEncoding(encoding);
  CnnEnergyConfig energy_config;
  energy_config.max_triangles = 2000;
  CnnEnergy energy(network, energy_config);

  Learning learning;
  learning.before = Rank(energy, held_out);
  std::vector<TrainingExample> examples;
  for (LabelledFrame& labelled : training) {
    TrainingExample& example = examples.emplace_back();
    example.ground_truth = labelled.frame.truth;
    example.make_input = [&energy, &labelled](const std::vector<Pose>& poses) {
      return energy.MakeInput(labelled.frame.observation(), poses);
    };
  }
  // The chain starts where "inference" with the current weights ends: the
  // lowest energy among the frame's candidates.
  auto initializer = [&](int example, Rng&) {
    LabelledFrame& labelled = training[example];
    std::vector<Pose> candidates = labelled.wrong;
    candidates.push_back(labelled.near_truth);
    const std::vector<double> e =
        energy.EvaluateBatch(labelled.frame.observation(), candidates);
    return MaximumLikelihoodTrainer::ChainStart{
        candidates[std::min_element(e.begin(), e.end()) - e.begin()], {}, {}};
  };
  TrainerConfig config;
  config.metropolis.sigmas = {0.03, 3.0};
  config.metropolis.num_steps = 30;
  config.metropolis.burn_in = 10;
  config.step_rule = setup.step_rule;
  config.schedule.scale = setup.rate_scale;
  config.num_steps = 60;
  config.validation_interval = 1000;  // no validation: judged below
  MaximumLikelihoodTrainer trainer(config, *network, examples, initializer,
                                   [] { return Validation{}; });
  EXPECT_EQ(trainer.Run(7).step, 60);
  learning.after = Rank(energy, held_out);
  std::printf("held-out truth below wrong: %.3f -> %.3f, gap %.3f -> %.3f\n",
              learning.before.truth_below_wrong,
              learning.after.truth_below_wrong, learning.before.normalised_gap,
              learning.after.normalised_gap);
  return learning;
}

class CnnEnergyLearningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ConfigureAllocatorForTorch(2); }
};

TEST_F(CnnEnergyLearningTest, PosesynthSetupRanksHeldOutTruthBelowWrongPoses) {
  EXPECT_TRUE(TrainAndRank({1.0, StepRule::kLayerNormalized, 1e-3}).learned());
}

// posesynth's mean over C4's maps (docs/cnn_energy.md, "The global pool")
// at its rate learns too.
TEST_F(CnnEnergyLearningTest, MeanPoolRanksHeldOutTruthBelowWrongPoses) {
  EXPECT_TRUE(
      TrainAndRank({1.0, StepRule::kLayerNormalized, 3e-3, GlobalPool::kMean})
          .learned());
}

// The negative control: the paper's inputs in millimetres saturate C1 (its
// tanh units at |h| > 0.99 for most pixels) and this setup does not learn,
// so the criterion above can fail.
TEST_F(CnnEnergyLearningTest, MillimetreInputsDoNotLearn) {
  EXPECT_FALSE(TrainAndRank({0.0, StepRule::kSgd, 1e-4}).learned());
}

}  // namespace
}  // namespace posesynth

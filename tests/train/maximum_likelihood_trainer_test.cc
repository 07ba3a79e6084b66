#include "posesynth/train/maximum_likelihood_trainer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"
#include "posesynth/estimate/ceres_refinement.h"

namespace posesynth {
namespace {

constexpr int kSize = 16;

CnnArchitecture TinyArchitecture() {
  CnnArchitecture a;
  a.input_size_px = kSize;
  a.conv1 = 4;
  a.conv2 = 4;
  a.conv3 = 4;
  a.conv4 = 6;
  a.fc1 = 6;
  a.fc2 = 6;
  return a;
}

// A tiny generated pose problem in the form the CNN energy has: channel 0
// an "observed" blob at the image centre, channel 1 the "rendered" blob
// moved by the pose's x/y offset from the ground truth (2 mm per pixel),
// channel 2 its depth offset / 10 mm, channel 3 the rotation angle to the
// ground truth in rad, channels 4-5 a fixed per-image pattern.
TrainingExample ToyExample(const Pose& truth, uint64_t seed) {
  std::vector<float> pattern(2 * kSize * kSize);
  Rng rng(seed);
  for (float& v : pattern) v = static_cast<float>(rng.Uniform(-1, 1));
  TrainingExample example;
  example.ground_truth = truth;
  example.make_input = [truth, pattern](const std::vector<Pose>& poses) {
    CnnInput input(static_cast<int>(poses.size()), 6, kSize);
    for (int k = 0; k < input.batch; ++k) {
      const Eigen::Vector3d d =
          poses[k].translation_mm() - truth.translation_mm();
      const double angle =
          RotationAngleBetween(poses[k].rotation(), truth.rotation());
      for (int r = 0; r < kSize; ++r) {
        for (int c = 0; c < kSize; ++c) {
          const double c0 = kSize / 2.0;
          const double dx = c - c0, dy = r - c0;
          const double rx = c - c0 - d.x() / 2, ry = r - c0 - d.y() / 2;
          input.at(k, 0, r, c) = std::exp(-(dx * dx + dy * dy) / 8.0);
          input.at(k, 1, r, c) = std::exp(-(rx * rx + ry * ry) / 8.0);
          input.at(k, 2, r, c) = static_cast<float>(d.z() / 10.0);
          input.at(k, 3, r, c) = static_cast<float>(angle);
          input.at(k, 4, r, c) = pattern[r * kSize + c];
          input.at(k, 5, r, c) = pattern[kSize * kSize + r * kSize + c];
        }
      }
    }
    return input;
  };
  return example;
}

Pose Perturbed(const Pose& pose, double rotation_rad, double translation_mm,
               Rng& rng) {
  Eigen::Vector3d e, t;
  for (int i = 0; i < 3; ++i) e[i] = rng.Gaussian(0, rotation_rad);
  for (int i = 0; i < 3; ++i) t[i] = rng.Gaussian(0, translation_mm);
  return Pose(SO3Exp(e) * pose.rotation(), pose.translation_mm() + t);
}

// A chain start at `pose` without search candidates (the paper's).
MaximumLikelihoodTrainer::ChainStart StartAt(const Pose& pose) {
  return {pose, {}, {}};
}

std::vector<TrainingExample> ToyExamples(int count, uint64_t seed) {
  Rng rng(seed);
  std::vector<TrainingExample> examples;
  for (int i = 0; i < count; ++i) {
    const Pose truth(
        SO3Exp(Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian())),
        Eigen::Vector3d(0, 0, 600 + 50 * i));
    examples.push_back(ToyExample(truth, seed + i));
  }
  return examples;
}

// mean over images and fixed perturbed poses of E(perturbed) - E(H_gt).
double Margin(const EnergyNetwork& network,
              const std::vector<TrainingExample>& examples) {
  Rng rng(99);
  double sum = 0.0;
  int count = 0;
  for (const TrainingExample& example : examples) {
    std::vector<Pose> poses = {example.ground_truth};
    for (int k = 0; k < 10; ++k) {
      poses.push_back(Perturbed(example.ground_truth, 0.3, 8.0, rng));
    }
    const std::vector<double> e = network.Forward(example.make_input(poses));
    for (int k = 1; k < 11; ++k) sum += e[k] - e[0];
    count += 10;
  }
  return sum / count;
}

// Percent of images whose ground truth has lower energy than each of 5
// fixed perturbed poses (what the inference would need).
double Accuracy(const EnergyNetwork& network,
                const std::vector<TrainingExample>& examples) {
  Rng rng(7);
  int correct = 0;
  for (const TrainingExample& example : examples) {
    std::vector<Pose> poses = {example.ground_truth};
    for (int k = 0; k < 5; ++k) {
      poses.push_back(Perturbed(example.ground_truth, 0.3, 8.0, rng));
    }
    const std::vector<double> e = network.Forward(example.make_input(poses));
    bool best = true;
    for (int k = 1; k < 6; ++k) best = best && e[0] < e[k];
    correct += best;
  }
  return 100.0 * correct / examples.size();
}

TrainerConfig ToyConfig(const std::string& checkpoint, int num_steps) {
  TrainerConfig config;
  config.metropolis.sigmas = {0.08, 3.0};
  config.metropolis.num_steps = 40;
  config.metropolis.burn_in = 10;
  config.schedule.scale = 2e-2;
  config.num_steps = num_steps;
  config.validation_interval = 2;
  config.checkpoint_path = checkpoint;
  return config;
}

class MaximumLikelihoodTrainerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ConfigureAllocatorForTorch(2); }

  // A fresh path in the test's temporary folder, removed after the test.
  std::string TempPath(const std::string& name) {
    const std::string path =
        ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
    std::remove(path.c_str());
    temp_paths_.push_back(path);
    return path;
  }
  void TearDown() override {
    for (const std::string& path : temp_paths_) std::remove(path.c_str());
  }

 private:
  std::vector<std::string> temp_paths_;
};

TEST_F(MaximumLikelihoodTrainerTest, BatchWeightsMergeRepeatedSamples) {
  const Pose truth;
  const Pose a(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0));
  const Pose b(Eigen::Matrix3d::Identity(), Eigen::Vector3d(2, 0, 0));
  const LikelihoodGradientBatch batch =
      MakeLikelihoodGradientBatch(truth, {a, a, a, b});
  ASSERT_EQ(batch.poses.size(), 3u);
  EXPECT_EQ(batch.weights, (std::vector<double>{1.0, -0.75, -0.25}));
  EXPECT_EQ(batch.poses[2].translation_mm(), b.translation_mm());
  EXPECT_THROW(MakeLikelihoodGradientBatch(truth, {}), Error);
}

TEST_F(MaximumLikelihoodTrainerTest, SpreadTruthSharesThePositiveWeight) {
  const Pose truth;
  const Pose p(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 1, 0));
  const Pose a(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0));
  const LikelihoodGradientBatch batch =
      MakeLikelihoodGradientBatch(std::vector<Pose>{truth, p, p, p}, {a, a});
  ASSERT_EQ(batch.poses.size(), 5u);
  EXPECT_EQ(batch.weights, (std::vector<double>{0.25, 0.25, 0.25, 0.25, -1.0}));
  EXPECT_THROW(MakeLikelihoodGradientBatch(std::vector<Pose>{}, {a}), Error);
}

TEST_F(MaximumLikelihoodTrainerTest, TruthSpreadDrawsItsPositivesFromTheRng) {
  // With a spread, the step's gradient batch holds count positives: the
  // trainer's log still reports E(H_gt) of the exact truth first, and a run
  // differs from the paper's (count 1) only through the extra positives.
  const std::vector<TrainingExample> examples = ToyExamples(2, 31);
  auto run = [&](int count) {
    Rng init(5);
    EnergyNetwork network(TinyArchitecture(), init);
    TrainerConfig config = ToyConfig("", 2);
    config.truth_spread.count = count;
    MaximumLikelihoodTrainer trainer(
        config, network, examples,
        [&](int i, Rng&) { return StartAt(examples[i].ground_truth); },
        [&]() {
          return Validation{Accuracy(network, examples), 2};
        });
    const TrainingState state = trainer.Run(3);
    return std::make_pair(state.log[0].energy_ground_truth, state.parameters);
  };
  const auto paper = run(1);
  const auto spread = run(8);
  EXPECT_EQ(paper.first, spread.first);  // the same first chain and truth
  EXPECT_NE(paper.second, spread.second);
  Rng init(5);
  EnergyNetwork network(TinyArchitecture(), init);
  TrainerConfig bad = ToyConfig("", 2);
  bad.truth_spread.count = 0;
  EXPECT_THROW(
      MaximumLikelihoodTrainer(
          bad, network, examples,
          [&](int i, Rng&) { return StartAt(examples[i].ground_truth); },
          [] { return Validation{}; }),
      Error);
}

TEST_F(MaximumLikelihoodTrainerTest, SearchBatchIsTheSoftmaxOverTruthAndWrong) {
  const Pose truth;
  const Pose a(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0));
  const Pose b(Eigen::Matrix3d::Identity(), Eigen::Vector3d(2, 0, 0));
  // exp(-E) = 1, 1/2, 1/2: the truth's share 1/2.
  double share = -1.0;
  LikelihoodGradientBatch batch = MakeSearchLikelihoodBatch(
      truth, {a, b}, {0.0, std::log(2.0), std::log(2.0)}, &share);
  ASSERT_EQ(batch.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(share, 0.5);
  EXPECT_DOUBLE_EQ(batch.weights[0], 0.5);
  EXPECT_DOUBLE_EQ(batch.weights[1], -0.25);
  EXPECT_DOUBLE_EQ(batch.weights[2], -0.25);
  EXPECT_EQ(batch.poses[2].translation_mm(), b.translation_mm());
  // Energies far apart (the paper's x1000 output) do not overflow: a truth
  // far above a wrong candidate gets the whole push.
  batch = MakeSearchLikelihoodBatch(truth, {a}, {5000.0, -5000.0}, &share);
  EXPECT_EQ(share, 0.0);
  EXPECT_EQ(batch.weights, (std::vector<double>{1.0, -1.0}));
  // A truth far below: nothing left to learn.
  batch = MakeSearchLikelihoodBatch(truth, {a}, {-5000.0, 5000.0}, &share);
  EXPECT_EQ(share, 1.0);
  EXPECT_EQ(batch.weights, (std::vector<double>{0.0, 0.0}));
  EXPECT_THROW(MakeSearchLikelihoodBatch(truth, {a, b}, {0.0, 1.0}, &share),
               Error);
  // A correct candidate b beside the truth: q = 1/2 each, w = 1/3 each.
  batch = MakeSearchLikelihoodBatch(std::vector<Pose>{truth, b}, {a},
                                    {0.0, 0.0, 0.0}, &share);
  ASSERT_EQ(batch.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(share, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(batch.weights[0], 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(batch.weights[1], 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(batch.weights[2], -1.0 / 3.0);
  EXPECT_EQ(batch.poses[1].translation_mm(), b.translation_mm());
  EXPECT_THROW(
      MakeSearchLikelihoodBatch(std::vector<Pose>{}, {a}, {0.0}, &share),
      Error);
}

TEST_F(MaximumLikelihoodTrainerTest,
       SearchGradientEqualsFiniteDifferenceOfLoss) {
  // L_S(theta) = -ln sum_{p in P} exp(-E(p)) + ln sum_{P u S} exp(-E(H)),
  // with P = {H_gt} (the truth alone) and P = {H_gt, two near poses}.
  for (int num_positives : {1, 3}) {
    Rng rng(4);
    EnergyNetwork network(TinyArchitecture(), rng);
    const TrainingExample example = ToyExamples(1, 9)[0];
    std::vector<Pose> positives = {example.ground_truth};
    for (int k = 1; k < num_positives; ++k) {
      positives.push_back(Perturbed(example.ground_truth, 0.05, 2.0, rng));
    }
    std::vector<Pose> wrong;
    for (int k = 0; k < 5; ++k) {
      wrong.push_back(Perturbed(example.ground_truth, 1.0, 20.0, rng));
    }
    std::vector<Pose> poses = positives;
    poses.insert(poses.end(), wrong.begin(), wrong.end());
    const CnnInput input = example.make_input(poses);
    const LikelihoodGradientBatch batch = MakeSearchLikelihoodBatch(
        positives, wrong, network.Forward(input), nullptr);
    network.ZeroGradient();
    network.AccumulateGradient(example.make_input(batch.poses), batch.weights);
    const std::vector<float> gradient = network.Gradient();
    const std::vector<float> p = network.Parameters();
    auto loss = [&](const std::vector<float>& parameters) {
      network.SetParameters(parameters);
      const std::vector<double> e = network.Forward(input);
      double positive = 0.0, all = 0.0;
      for (size_t k = 0; k < e.size(); ++k) {
        const double density = std::exp(e[0] - e[k]);  // shifted by E(H_gt)
        all += density;
        if (k < positives.size()) positive += density;
      }
      return std::log(all) - std::log(positive);
    };
    const double h = 1e-3;
    for (size_t i = 0; i < p.size(); i += 29) {
      std::vector<float> plus = p, minus = p;
      plus[i] += h;
      minus[i] -= h;
      const double numeric = (loss(plus) - loss(minus)) / (2 * h);
      EXPECT_NEAR(gradient[i], numeric, 2e-3 + 1e-2 * std::abs(numeric))
          << num_positives << " positives, parameter " << i;
    }
  }
}

TEST_F(MaximumLikelihoodTrainerTest, SearchNegativesPushFarCandidatesUp) {
  // Chains near the truth shape the energy there; the search's wrong
  // candidates, 1.5 rad away, are what the inference must rank above the
  // truth. With them in the gradient the truth's share among them rises
  // (measured: 0.197 -> 0.503; with the chain alone, search_negatives 0,
  // 0.197 -> 0.247, which fails this test).
  const std::vector<TrainingExample> examples = ToyExamples(4, 13);
  Rng far_rng(8);
  std::vector<std::vector<Pose>> far(examples.size());
  for (size_t i = 0; i < examples.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      far[i].push_back(Perturbed(examples[i].ground_truth, 1.5, 30.0, far_rng));
    }
  }
  auto truth_share = [&](const EnergyNetwork& network) {
    double sum = 0.0;
    for (size_t i = 0; i < examples.size(); ++i) {
      std::vector<Pose> poses = {examples[i].ground_truth};
      poses.insert(poses.end(), far[i].begin(), far[i].end());
      double share = 0.0;
      MakeSearchLikelihoodBatch(examples[i].ground_truth, far[i],
                                network.Forward(examples[i].make_input(poses)),
                                &share);
      sum += share / examples.size();
    }
    return sum;
  };
  Rng init(6);
  EnergyNetwork network(TinyArchitecture(), init);
  network.ScaleOutputLayer(10.0);
  const double before = truth_share(network);
  TrainerConfig config = ToyConfig("", 12);
  config.search_negatives = 3;  // of the 4: the cap applies
  MaximumLikelihoodTrainer trainer(
      config, network, examples,
      [&](int i, Rng&) {
        return MaximumLikelihoodTrainer::ChainStart{
            examples[i].ground_truth, far[i], {}};
      },
      [] { return Validation{}; });
  const TrainingState state = trainer.Run(5);
  for (const TrainingLogRow& row : state.log) {
    EXPECT_GE(row.search_truth_share, 0.0);
    EXPECT_LE(row.search_truth_share, 1.0);
  }
  const double after = truth_share(network);
  std::printf("truth's share among the far candidates: %.3f -> %.3f\n", before,
              after);
  EXPECT_GT(after, before + 0.2);
  config.search_negatives = -1;
  EXPECT_THROW(
      MaximumLikelihoodTrainer(
          config, network, examples,
          [&](int i, Rng&) { return StartAt(examples[i].ground_truth); },
          [] { return Validation{}; }),
      Error);
}

TEST_F(MaximumLikelihoodTrainerTest, LogsWhereEachChainRanAgainstTheTruth) {
  // Chains started 30 degrees and 20 mm from the truth: the log says so,
  // and the median of their samples is a distance from the truth too.
  const std::vector<TrainingExample> examples = ToyExamples(2, 17);
  auto start_of = [&](int i) {
    const Pose& truth = examples[i].ground_truth;
    return Pose(
        SO3Exp(Eigen::Vector3d(0, 0, 30.0 * M_PI / 180.0)) * truth.rotation(),
        truth.translation_mm() + Eigen::Vector3d(0, 20, 0));
  };
  Rng init(4);
  EnergyNetwork network(TinyArchitecture(), init);
  MaximumLikelihoodTrainer trainer(
      ToyConfig("", 3), network, examples,
      [&](int i, Rng&) {
        return MaximumLikelihoodTrainer::ChainStart{start_of(i), {}, {}};
      },
      [] { return Validation{}; });
  const TrainingState state = trainer.Run(9);
  ASSERT_EQ(state.log.size(), 3u);
  for (const TrainingLogRow& row : state.log) {
    EXPECT_NEAR(row.chain_start_rotation_deg, 30.0, 1e-6);
    EXPECT_NEAR(row.chain_start_translation_mm, 20.0, 1e-6);
    EXPECT_GT(row.chain_rotation_deg, 0.0);
    EXPECT_LT(row.chain_rotation_deg, 90.0);
    EXPECT_LT(row.chain_translation_mm, 80.0);
  }
}

TEST_F(MaximumLikelihoodTrainerTest, RankingBatchIsTheSoftplusGradient) {
  // L_R = (w / n) sum softplus(E_near - E_far): each pair's weight is
  // (w / n) sigmoid(E_near - E_far), + on the nearer pose, - on the farther.
  const Pose a, b(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 0, 0));
  const LikelihoodGradientBatch batch =
      MakeNearRankingBatch({a, a}, {b, b}, {0.0, 3.0}, {0.0, 1.0}, 4.0);
  ASSERT_EQ(batch.poses.size(), 4u);
  EXPECT_NEAR(batch.weights[0], 2.0 * 0.5, 1e-12);
  EXPECT_NEAR(batch.weights[1], -2.0 * 0.5, 1e-12);
  const double s = 1.0 / (1.0 + std::exp(-2.0));
  EXPECT_NEAR(batch.weights[2], 2.0 * s, 1e-12);
  EXPECT_NEAR(batch.weights[3], -2.0 * s, 1e-12);
  EXPECT_THROW(MakeNearRankingBatch({a}, {b, b}, {0.0}, {0.0, 1.0}, 1.0),
               Error);
}

// The steps a trainer of `config` runs, chains started at the truth (or the
// posesynth::Error its construction throws).
size_t StepsRun(const TrainerConfig& config, EnergyNetwork& network,
                const std::vector<TrainingExample>& examples) {
  MaximumLikelihoodTrainer trainer(
      config, network, examples,
      [&](int i, Rng&) { return StartAt(examples[i].ground_truth); },
      [] { return Validation{}; });
  return trainer.Run(3).log.size();
}

TEST_F(MaximumLikelihoodTrainerTest, FarPosesOnThePixelScaleOfEachAxis) {
  // With sigma_px, Minus_S(H_far, H_gt) on the manifold of the steps S is
  // N(0, sigma_px^2) per axis: each axis moves about sigma_px pixels, depth
  // by its own (larger) step. Without it, the proposal's sigmas in rad / mm.
  const Pose truth(SO3Exp(Eigen::Vector3d(0.3, -0.2, 0.1)),
                   Eigen::Vector3d(40, -20, 900));
  Vector6d steps;
  steps << 0.004, 0.004, 0.004, 1.6, 1.6, 12.0;
  const ScaledSo3R3Manifold manifold(steps);
  const PoseParameters x = PoseToParameters(truth);
  auto spread = [&](const NearTruthRanking& ranking, const Vector6d& unit) {
    Rng rng(5);
    constexpr int kDraws = 4000;
    Vector6d sum_squares = Vector6d::Zero();
    for (int k = 0; k < kDraws; ++k) {
      const PoseParameters y =
          PoseToParameters(DrawFarPose(ranking, truth, steps, rng));
      Vector6d u;
      manifold.Minus(y.data(), x.data(), u.data());
      sum_squares += (u.cwiseProduct(steps).cwiseQuotient(unit)).cwiseAbs2();
    }
    return Vector6d((sum_squares / kDraws).cwiseSqrt());
  };
  NearTruthRanking pixels;
  pixels.sigma_px = 2.0;
  const Vector6d px = spread(pixels, steps);
  for (int i = 0; i < kPoseTangentSize; ++i) EXPECT_NEAR(px[i], 2.0, 0.1);

  // The proposal: Ceres' half-angle units are half the Euler angle.
  NearTruthRanking proposal;
  proposal.sigmas = {0.05, 10.0};
  Vector6d physical;
  physical << 0.5, 0.5, 0.5, 1.0, 1.0, 1.0;
  const Vector6d metric = spread(proposal, physical);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(metric[i], 0.05, 0.003);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(metric[i], 10.0, 0.5);

  Rng rng(1);
  EXPECT_THROW(DrawFarPose(pixels, truth, Vector6d::Zero(), rng), Error);
}

TEST_F(MaximumLikelihoodTrainerTest, PixelRankingNeedsEachExamplesSteps) {
  std::vector<TrainingExample> examples = ToyExamples(2, 23);
  TrainerConfig config = ToyConfig("", 1);
  config.near_ranking.pairs = 2;
  config.near_ranking.sigma_px = 2.0;
  Rng init(2);
  EnergyNetwork network(TinyArchitecture(), init);
  auto make = [&] { return StepsRun(config, network, examples); };
  EXPECT_THROW(make(), Error);  // the toy examples know no steps
  for (TrainingExample& example : examples) {
    example.pixel_tangent_steps << 0.01, 0.01, 0.01, 2.0, 2.0, 10.0;
  }
  EXPECT_EQ(make(), 1u);
  config.near_ranking.sigma_px = -1.0;
  EXPECT_THROW(make(), Error);
}

// The toy examples with an observation that can be moved along the rays:
// the toy's depth channel (2) offset by shift_mm / 10, as a pose's depth
// offset is.
std::vector<TrainingExample> ShiftableToyExamples(int count, uint64_t seed) {
  std::vector<TrainingExample> examples = ToyExamples(count, seed);
  for (TrainingExample& example : examples) {
    example.pixel_tangent_steps << 0.01, 0.01, 0.01, 2.0, 2.0, 10.0;
    example.make_shifted_input = [make = example.make_input](
                                     const std::vector<Pose>& poses,
                                     double shift_mm) {
      CnnInput input = make(poses);
      for (int k = 0; k < input.batch; ++k)
        for (int r = 0; r < kSize; ++r)
          for (int c = 0; c < kSize; ++c)
            input.at(k, 2, r, c) += static_cast<float>(shift_mm / 10.0);
      return input;
    };
  }
  return examples;
}

// The toy network after 4 layer-normalised steps with `pairs` depth pairs
// at weight 20 (0: without L_D), each chain started at the truth.
EnergyNetwork DepthRankingTrained(const std::vector<TrainingExample>& examples,
                                  int pairs, bool move_pose) {
  TrainerConfig config = ToyConfig("", 12);
  config.depth_ranking.pairs = pairs;
  config.depth_ranking.weight = 20.0;
  config.depth_ranking.move_pose = move_pose;
  config.step_rule = StepRule::kLayerNormalized;
  Rng init(8);
  EnergyNetwork network(TinyArchitecture(), init);
  network.ScaleOutputLayer(10.0);
  MaximumLikelihoodTrainer trainer(
      config, network, examples,
      [&](int i, Rng&) { return StartAt(examples[i].ground_truth); },
      [] { return Validation{}; });
  trainer.Run(4);
  return network;
}

TEST_F(MaximumLikelihoodTrainerTest, DepthRankingRaisesTheShiftedTruth) {
  // The same steps with and without L_D: with it, the truth scores higher
  // on its observation moved 20-30 mm either way, relative to its own.
  const std::vector<TrainingExample> examples = ShiftableToyExamples(3, 31);
  auto margin = [&](const EnergyNetwork& network) {
    double sum = 0.0;
    for (const TrainingExample& example : examples) {
      const std::vector<Pose> truth = {example.ground_truth};
      const double own = network.Forward(example.make_input(truth))[0];
      for (const double shift_mm : {-30.0, -20.0, 20.0, 30.0}) {
        sum += network.Forward(example.make_shifted_input(truth, shift_mm))[0] -
               own;
      }
    }
    return sum / (4.0 * examples.size());
  };
  const double without = margin(DepthRankingTrained(examples, 0, false));
  const double with = margin(DepthRankingTrained(examples, 4, false));
  std::printf("E(truth | shifted) - E(truth): %.4f without L_D, %.4f with\n",
              without, with);
  EXPECT_GT(with, without + 1e-3);
}

TEST_F(MaximumLikelihoodTrainerTest, DepthRankingOfMovedPosesRaisesThem) {
  // move_pose: the same steps with and without L_D on poses moved along z,
  // on examples that cannot shift their observation: with it, the truth
  // moved 20-30 mm either way scores higher, relative to the truth.
  std::vector<TrainingExample> examples = ToyExamples(3, 31);
  for (TrainingExample& example : examples) {
    example.pixel_tangent_steps << 0.01, 0.01, 0.01, 2.0, 2.0, 10.0;
  }
  auto margin = [&](const EnergyNetwork& network) {
    double sum = 0.0;
    for (const TrainingExample& example : examples) {
      std::vector<Pose> poses = {example.ground_truth};
      for (const double dz_mm : {-30.0, -20.0, 20.0, 30.0}) {
        poses.emplace_back(example.ground_truth.rotation(),
                           example.ground_truth.translation_mm() +
                               Eigen::Vector3d(0, 0, dz_mm));
      }
      const std::vector<double> e = network.Forward(example.make_input(poses));
      for (size_t k = 1; k < e.size(); ++k) sum += e[k] - e[0];
    }
    return sum / (4.0 * examples.size());
  };
  const double without = margin(DepthRankingTrained(examples, 0, true));
  const double with = margin(DepthRankingTrained(examples, 4, true));
  std::printf("E(truth moved in z) - E(truth): %.4f without L_D, %.4f with\n",
              without, with);
  EXPECT_GT(with, without + 1e-3);
}

TEST_F(MaximumLikelihoodTrainerTest, DepthRankingNeedsShiftableExamples) {
  std::vector<TrainingExample> examples = ToyExamples(2, 23);
  TrainerConfig config = ToyConfig("", 1);
  config.depth_ranking.pairs = 2;
  Rng init(2);
  EnergyNetwork network(TinyArchitecture(), init);
  auto make = [&] { return StepsRun(config, network, examples); };
  EXPECT_THROW(make(), Error);
  examples = ShiftableToyExamples(2, 23);
  EXPECT_EQ(make(), 1u);
  config.depth_ranking.max_shift_px = 0.0;
  EXPECT_THROW(make(), Error);
  // Moving the pose needs the depth step, not a shiftable observation.
  config.depth_ranking.max_shift_px = 3.0;
  config.depth_ranking.move_pose = true;
  examples = ToyExamples(2, 23);
  EXPECT_THROW(make(), Error);
  for (TrainingExample& example : examples) {
    example.pixel_tangent_steps << 0.01, 0.01, 0.01, 2.0, 2.0, 10.0;
  }
  EXPECT_EQ(make(), 1u);
}

TEST_F(MaximumLikelihoodTrainerTest, RankingStepsOrderPosesNearTheTruth) {
  // Steps on L_R alone order (nearer, farther) pairs around the truth that
  // the steps never saw: the mean of E(far) - E(near) over fresh pairs rises,
  // and falls when the pairs are given the wrong way round. (On this toy
  // problem maximum likelihood alone orders them as well, so the trainer's
  // use of the term is measured by the runs of docs/cnn_energy_probe.md.)
  const TrainingExample example = ToyExamples(1, 29)[0];
  auto pairs = [&](uint64_t seed, std::vector<Pose>* near,
                   std::vector<Pose>* far) {
    Rng rng(seed);
    for (int k = 0; k < 30; ++k) {
      far->push_back(Perturbed(example.ground_truth, 0.1, 6.0, rng));
      near->push_back(InterpolatePose(example.ground_truth, far->back(),
                                      rng.Uniform(0.2, 0.8)));
    }
  };
  std::vector<Pose> test_near, test_far;
  pairs(41, &test_near, &test_far);
  auto margin = [&](const EnergyNetwork& network) {
    const std::vector<double> e_near =
        network.Forward(example.make_input(test_near));
    const std::vector<double> e_far =
        network.Forward(example.make_input(test_far));
    double sum = 0.0;
    for (size_t k = 0; k < e_near.size(); ++k) sum += e_far[k] - e_near[k];
    return sum / e_near.size();
  };
  auto trained = [&](bool right_way_round) {
    Rng init(13);
    EnergyNetwork network(TinyArchitecture(), init);
    network.ScaleOutputLayer(10.0);
    for (int step = 0; step < 10; ++step) {
      std::vector<Pose> near, far;
      pairs(100 + step, &near, &far);
      if (!right_way_round) std::swap(near, far);
      const LikelihoodGradientBatch batch = MakeNearRankingBatch(
          near, far, network.Forward(example.make_input(near)),
          network.Forward(example.make_input(far)), 1.0);
      network.ZeroGradient();
      network.AccumulateGradient(example.make_input(batch.poses),
                                 batch.weights);
      network.SgdStep(1e-2);
    }
    return margin(network);
  };
  Rng init(13);
  EnergyNetwork initial(TinyArchitecture(), init);
  initial.ScaleOutputLayer(10.0);
  const double before = margin(initial);
  const double right = trained(true), wrong = trained(false);
  std::printf(
      "E(far) - E(near) on fresh pairs: %.4f -> %.4f (%.4f the wrong "
      "way round)\n",
      before, right, wrong);
  EXPECT_GT(right, before + 1e-3);
  EXPECT_LT(wrong, before - 1e-3);
}

TEST_F(MaximumLikelihoodTrainerTest, SearchPositivesJoinTheTruth) {
  // The first step's logged share is that of the positives among P u S, on
  // the same network and chain: a correct candidate beside H_gt adds to it
  // when search_positives lets it in, and nothing when it is 0.
  const std::vector<TrainingExample> examples = ToyExamples(1, 17);
  Rng rng(3);
  const Pose truth = examples[0].ground_truth;
  const std::vector<Pose> right = {Perturbed(truth, 0.02, 1.0, rng)};
  const std::vector<Pose> wrong = {Perturbed(truth, 1.5, 30.0, rng),
                                   Perturbed(truth, 1.5, 30.0, rng)};
  auto first_share = [&](int search_positives) {
    Rng init(6);
    EnergyNetwork network(TinyArchitecture(), init);
    TrainerConfig config = ToyConfig("", 1);
    config.search_negatives = 2;
    config.search_positives = search_positives;
    MaximumLikelihoodTrainer trainer(
        config, network, examples,
        [&](int, Rng&) {
          return MaximumLikelihoodTrainer::ChainStart{truth, wrong, right};
        },
        [] { return Validation{}; });
    return trainer.Run(5).log.at(0).search_truth_share;
  };
  const double truth_alone = first_share(0);
  EXPECT_GT(truth_alone, 0.0);
  EXPECT_GT(first_share(1), truth_alone);
  EXPECT_EQ(first_share(0), truth_alone);
}

TEST_F(MaximumLikelihoodTrainerTest, GradientEqualsFiniteDifferenceOfLoss) {
  // L(theta) = E(H_gt) - (1/N) sum_k E(H_k) over a fixed sample set with
  // repeats (as a Metropolis chain has), by central differences.
  Rng rng(1);
  EnergyNetwork network(TinyArchitecture(), rng);
  std::vector<float> p = network.Parameters();
  for (float& v : p) v *= 2.0f;
  network.SetParameters(p);
  const TrainingExample example = ToyExamples(1, 3)[0];
  std::vector<Pose> samples;
  for (int k = 0; k < 6; ++k) {
    const Pose s = Perturbed(example.ground_truth, 0.2, 6.0, rng);
    for (int repeat = 0; repeat <= k % 3; ++repeat) samples.push_back(s);
  }
  const LikelihoodGradientBatch batch =
      MakeLikelihoodGradientBatch(example.ground_truth, samples);
  network.ZeroGradient();
  network.AccumulateGradient(example.make_input(batch.poses), batch.weights);
  const std::vector<float> gradient = network.Gradient();

  std::vector<Pose> all = {example.ground_truth};
  all.insert(all.end(), samples.begin(), samples.end());
  const CnnInput input = example.make_input(all);
  auto loss = [&](const std::vector<float>& parameters) {
    network.SetParameters(parameters);
    const std::vector<double> e = network.Forward(input);
    double mean = 0.0;
    for (size_t k = 1; k < e.size(); ++k) mean += e[k] / samples.size();
    return e[0] - mean;
  };
  const double h = 1e-3;  // see EnergyNetworkTest for the float32 budget
  for (size_t i = 0; i < p.size(); i += 29) {
    std::vector<float> plus = p, minus = p;
    plus[i] += h;
    minus[i] -= h;
    const double numeric = (loss(plus) - loss(minus)) / (2 * h);
    EXPECT_NEAR(gradient[i], numeric, 2e-3 + 1e-2 * std::abs(numeric)) << i;
  }
}

TEST_F(MaximumLikelihoodTrainerTest, OneStepLowersGroundTruthEnergyVsSamples) {
  Rng rng(2);
  EnergyNetwork network(TinyArchitecture(), rng);
  const TrainingExample example = ToyExamples(1, 5)[0];
  std::vector<Pose> samples;
  for (int k = 0; k < 20; ++k) {
    samples.push_back(Perturbed(example.ground_truth, 0.2, 6.0, rng));
  }
  std::vector<Pose> all = {example.ground_truth};
  all.insert(all.end(), samples.begin(), samples.end());
  const CnnInput input = example.make_input(all);
  auto margin = [&]() {
    const std::vector<double> e = network.Forward(input);
    double mean = 0.0;
    for (size_t k = 1; k < e.size(); ++k) mean += e[k] / samples.size();
    return mean - e[0];
  };
  const double before = margin();
  const LikelihoodGradientBatch batch =
      MakeLikelihoodGradientBatch(example.ground_truth, samples);
  network.ZeroGradient();
  network.AccumulateGradient(example.make_input(batch.poses), batch.weights);
  network.SgdStep(1e-2);
  EXPECT_GT(margin(), before);
}

TEST_F(MaximumLikelihoodTrainerTest, TrainingStepsSeparateTruthFromSamples) {
  Rng rng(3);
  EnergyNetwork network(TinyArchitecture(), rng);
  network.ScaleOutputLayer(100.0);  // as the paper's x1000, Sec. 4.2
  const std::vector<TrainingExample> examples = ToyExamples(4, 11);
  const double before = Margin(network, examples);
  MaximumLikelihoodTrainer trainer(
      ToyConfig("", 12), network, examples,
      [&](int i, Rng& r) {
        return StartAt(Perturbed(examples[i].ground_truth, 0.05, 2.0, r));
      },
      [&]() {
        return Validation{Accuracy(network, examples), 4};
      });
  const TrainingState state = trainer.Run(42);
  EXPECT_EQ(state.step, 12);
  ASSERT_EQ(state.log.size(), 12u);
  const double after = Margin(network, examples);
  // From ~0.03 to over 1: the truth becomes e times more probable than the
  // average perturbed pose, under the learned posterior.
  EXPECT_GT(after, before + 1.0);
  // The chains ran and moved; the rate follows the schedule.
  for (const TrainingLogRow& row : state.log) {
    EXPECT_GT(row.acceptance_rate, 0.0);
    EXPECT_DOUBLE_EQ(row.learning_rate,
                     ToyConfig("", 12).schedule.Rate(row.step));
  }
  // Validation after every 2nd step; the best weights are the ones of the
  // highest accuracy.
  double best = -1.0;
  for (const TrainingLogRow& row : state.log) {
    EXPECT_EQ(row.validation_accuracy >= 0.0, (row.step + 1) % 2 == 0);
    best = std::max(best, row.validation_accuracy);
  }
  EXPECT_EQ(state.best_accuracy, best);
  EXPECT_EQ(state.log[state.best_step - 1].validation_accuracy, best);
  EXPECT_EQ(state.parameters, network.Parameters());
  network.SetParameters(state.best_parameters);
  EXPECT_EQ(Accuracy(network, examples), best);
}

// posesynth's residual energy: the chain samples f + the fixed energy, and
// the log reports E(H_gt) with it. A fixed energy that forbids every move
// (1e9 per mm away from the truth) leaves each chain where it started.
TEST_F(MaximumLikelihoodTrainerTest, TheFixedEnergyIsPartOfTheSampledEnergy) {
  Rng rng(4);
  EnergyNetwork network(TinyArchitecture(), rng);
  std::vector<TrainingExample> examples = ToyExamples(2, 17);
  MaximumLikelihoodTrainer free_trainer(
      ToyConfig("", 2), network, examples,
      [&](int i, Rng&) { return StartAt(examples[i].ground_truth); },
      [] {
        return Validation{0.0, 1};
      });
  Rng free_rng(8);
  EXPECT_GT(free_trainer.Step(0, 0, free_rng).acceptance_rate, 0.0);

  for (TrainingExample& example : examples) {
    const Pose truth = example.ground_truth;
    example.fixed_energy = [truth](const std::vector<Pose>& poses) {
      std::vector<double> e;
      for (const Pose& pose : poses) {
        e.push_back(
            5.0 +
            1e9 * (pose.translation_mm() - truth.translation_mm()).norm());
      }
      return e;
    };
  }
  const double f_truth =
      network.Forward(examples[1].make_input({examples[1].ground_truth}))[0];
  MaximumLikelihoodTrainer fixed_trainer(
      ToyConfig("", 2), network, examples,
      [&](int i, Rng&) { return StartAt(examples[i].ground_truth); },
      [] {
        return Validation{0.0, 1};
      });
  Rng fixed_rng(8);
  const TrainingLogRow row = fixed_trainer.Step(0, 1, fixed_rng);
  EXPECT_EQ(row.acceptance_rate, 0.0);
  // float32 network passes: equal to a few ulp.
  EXPECT_NEAR(row.energy_ground_truth, f_truth + 5.0,
              1e-6 * std::abs(f_truth + 5.0));
  EXPECT_NEAR(row.mean_sample_energy, row.energy_ground_truth,
              1e-5 * std::abs(row.energy_ground_truth));
}

TEST_F(MaximumLikelihoodTrainerTest, ResumedRunEqualsUninterruptedRun) {
  const std::vector<TrainingExample> examples = ToyExamples(3, 21);
  auto run = [&](const std::string& checkpoint, int first_steps) {
    Rng init(4);
    EnergyNetwork network(TinyArchitecture(), init);
    network.ScaleOutputLayer(10.0);
    auto make_trainer = [&]() {
      return MaximumLikelihoodTrainer(
          ToyConfig(checkpoint, 6), network, examples,
          [&](int i, Rng& r) {
            return StartAt(Perturbed(examples[i].ground_truth, 0.05, 2.0, r));
          },
          [&]() {
            return Validation{Accuracy(network, examples), 4};
          });
    };
    if (first_steps > 0) {
      const TrainingState partial = make_trainer().Run(42, first_steps);
      EXPECT_EQ(partial.step, first_steps);
      // A new process: fresh random weights, everything from the file.
      Rng other(123);
      network = EnergyNetwork(TinyArchitecture(), other);
    }
    // The run says where it starts: after the checkpoint's steps.
    int steps_done = -1;
    TrainingState state = make_trainer().Run(
        42, -1, nullptr, [&](int done) { steps_done = done; });
    EXPECT_EQ(steps_done, first_steps);
    return state;
  };
  const TrainingState whole = run(TempPath("whole.ckpt"), 0);
  const std::string path = TempPath("resumed.ckpt");
  const TrainingState resumed = run(path, 3);
  EXPECT_EQ(resumed.step, 6);
  EXPECT_EQ(resumed.parameters, whole.parameters);
  EXPECT_EQ(resumed.best_parameters, whole.best_parameters);
  EXPECT_EQ(resumed.best_step, whole.best_step);
  EXPECT_EQ(resumed.rng_state, whole.rng_state);
  ASSERT_EQ(resumed.log.size(), whole.log.size());
  for (size_t i = 0; i < whole.log.size(); ++i) {
    EXPECT_EQ(resumed.log[i].energy_ground_truth,
              whole.log[i].energy_ground_truth);
    EXPECT_EQ(resumed.log[i].acceptance_rate, whole.log[i].acceptance_rate);
    EXPECT_EQ(resumed.log[i].validation_accuracy,
              whole.log[i].validation_accuracy);
  }
  // The checkpoint on disk is the final state, and no temporary is left.
  const TrainingState on_disk = ReadCheckpoint(path);
  EXPECT_EQ(on_disk.step, 6);
  EXPECT_EQ(on_disk.parameters, whole.parameters);
  EXPECT_FALSE(std::ifstream(path + ".partial").good());
}

// Runs the toy training for 6 steps, validating after every 2nd, and
// records the weights after each step and the weights each validation saw.
struct AveragedToyRun {
  TrainingState state;
  std::vector<std::vector<float>> after_step;
  std::vector<std::vector<float>> validated;
};
AveragedToyRun RunAveragedToy(int average_from_step) {
  const std::vector<TrainingExample> examples = ToyExamples(3, 21);
  Rng init(4);
  EnergyNetwork network(TinyArchitecture(), init);
  network.ScaleOutputLayer(10.0);
  TrainerConfig config = ToyConfig("", 6);
  config.average_from_step = average_from_step;
  AveragedToyRun run;
  MaximumLikelihoodTrainer trainer(
      config, network, examples,
      [&](int i, Rng& r) {
        return StartAt(Perturbed(examples[i].ground_truth, 0.05, 2.0, r));
      },
      [&]() {
        run.validated.push_back(network.Parameters());
        // A different accuracy at each validation, highest at the second.
        const double accuracy[] = {10.0, 30.0, 20.0};
        return Validation{accuracy[run.validated.size() - 1], 4};
      });
  run.state = trainer.Run(42, -1, [&](const TrainingLogRow&) {
    run.after_step.push_back(network.Parameters());
  });
  return run;
}

TEST_F(MaximumLikelihoodTrainerTest, AverageIsTheMeanOfTheLaterIterates) {
  const AveragedToyRun run = RunAveragedToy(2);
  ASSERT_EQ(run.after_step.size(), 6u);
  EXPECT_EQ(run.state.num_averaged, 4);
  const std::vector<float>& average = run.state.averaged_parameters;
  ASSERT_EQ(average.size(), run.after_step[0].size());
  double largest_step = 0.0;
  for (size_t i = 0; i < average.size(); ++i) {
    double mean = 0.0;
    for (int s = 2; s < 6; ++s) mean += run.after_step[s][i] / 4.0;
    EXPECT_NEAR(average[i], mean, 1e-6 * (1.0 + std::abs(mean))) << i;
    largest_step = std::max(
        largest_step, std::abs(double{run.after_step[5][i]} - average[i]));
  }
  // The weights moved: the mean differs from the last iterate.
  EXPECT_GT(largest_step, 1e-4);
}

TEST_F(MaximumLikelihoodTrainerTest, AveragingLeavesTheTrainingAsItWas) {
  const AveragedToyRun plain = RunAveragedToy(-1);
  const AveragedToyRun averaged = RunAveragedToy(2);
  EXPECT_EQ(plain.state.num_averaged, 0);
  EXPECT_TRUE(plain.state.averaged_parameters.empty());
  // The same steps bit for bit: validating the average puts the current
  // weights back.
  EXPECT_EQ(averaged.after_step, plain.after_step);
  EXPECT_EQ(averaged.state.parameters, plain.state.parameters);
  EXPECT_EQ(averaged.state.rng_state, plain.state.rng_state);
}

TEST_F(MaximumLikelihoodTrainerTest, ValidationScoresAndKeepsTheAverage) {
  const AveragedToyRun plain = RunAveragedToy(-1);
  const AveragedToyRun run = RunAveragedToy(0);
  ASSERT_EQ(run.validated.size(), 3u);  // after steps 2, 4, 6
  // Without averaging each validation sees the current weights, and the
  // best (30% at step 4) is the weights after step 4.
  EXPECT_EQ(plain.validated[1], plain.after_step[3]);
  EXPECT_EQ(plain.state.best_step, 4);
  EXPECT_EQ(plain.state.best_parameters, plain.after_step[3]);
  // With averaging from step 0 each sees the mean of the steps before it,
  // never the current weights, and the best kept is that mean.
  for (size_t v = 0; v < 3; ++v) {
    EXPECT_NE(run.validated[v], run.after_step[2 * v + 1]) << v;
  }
  EXPECT_EQ(run.validated[2], run.state.averaged_parameters);
  EXPECT_EQ(run.state.best_step, 4);
  EXPECT_EQ(run.state.best_parameters, run.validated[1]);
  // The run yields the final average, not the best validated one.
  EXPECT_EQ(ResultParameters(run.state), run.state.averaged_parameters);
  EXPECT_NE(ResultParameters(run.state), run.validated[1]);
}

TEST_F(MaximumLikelihoodTrainerTest, ValidationsBeforeTheAverageDoNotCompete) {
  // Averaging from step 2: the validation after step 2 (10%) sees the
  // current weights and is logged, but only the averages of steps 4 and 6
  // (30%, 20%) can be the best.
  const AveragedToyRun run = RunAveragedToy(2);
  EXPECT_EQ(run.validated[0], run.after_step[1]);
  EXPECT_EQ(run.state.log[1].validation_accuracy, 10.0);
  EXPECT_EQ(run.state.best_step, 4);
  EXPECT_EQ(run.state.best_accuracy, 30.0);
  EXPECT_EQ(run.state.best_parameters, run.validated[1]);
}

TEST_F(MaximumLikelihoodTrainerTest, ResumedAverageEqualsUninterrupted) {
  const std::vector<TrainingExample> examples = ToyExamples(3, 21);
  auto run = [&](const std::string& checkpoint, int first_steps) {
    Rng init(4);
    EnergyNetwork network(TinyArchitecture(), init);
    network.ScaleOutputLayer(10.0);
    TrainerConfig config = ToyConfig(checkpoint, 6);
    config.average_from_step = 1;
    auto make_trainer = [&]() {
      return MaximumLikelihoodTrainer(
          config, network, examples,
          [&](int i, Rng& r) {
            return StartAt(Perturbed(examples[i].ground_truth, 0.05, 2.0, r));
          },
          [&]() {
            return Validation{Accuracy(network, examples), 4};
          });
    };
    if (first_steps > 0) {
      make_trainer().Run(42, first_steps);
      Rng other(123);
      network = EnergyNetwork(TinyArchitecture(), other);
    }
    return make_trainer().Run(42);
  };
  const TrainingState whole = run(TempPath("avg_whole.ckpt"), 0);
  const TrainingState resumed = run(TempPath("avg_resumed.ckpt"), 3);
  EXPECT_EQ(resumed.num_averaged, 5);
  EXPECT_EQ(resumed.num_averaged, whole.num_averaged);
  EXPECT_EQ(resumed.averaged_parameters, whole.averaged_parameters);
  EXPECT_EQ(resumed.best_parameters, whole.best_parameters);
  EXPECT_EQ(resumed.parameters, whole.parameters);
}

TEST_F(MaximumLikelihoodTrainerTest, ResumeRefusesAnotherAverageStart) {
  // A checkpoint of 3 steps averaged from step 1 holds the mean of 2: it
  // cannot continue without an average (which would yield the stale mean)
  // nor averaged from step 0 (whose first step it never kept); averaged
  // from step 1 it continues. One without an average may start one at its
  // own step, not before.
  const std::vector<TrainingExample> examples = ToyExamples(2, 21);
  std::string path = TempPath("average_start.ckpt");
  Rng init(4);
  EnergyNetwork network(TinyArchitecture(), init);
  auto trainer = [&](int from) {
    TrainerConfig config = ToyConfig(path, 5);
    config.average_from_step = from;
    return MaximumLikelihoodTrainer(
        config, network, examples,
        [&](int i, Rng& r) {
          return StartAt(Perturbed(examples[i].ground_truth, 0.05, 2.0, r));
        },
        [] {
          return Validation{50.0, 4};
        });
  };
  trainer(1).Run(42, 3);
  for (int from : {-1, 0}) {
    try {
      trainer(from).Run(42, 0);
      ADD_FAILURE() << "resumed with average_from_step " << from;
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find(path), std::string::npos);
      EXPECT_NE(std::string(error.what()).find("holds the mean of 2 steps"),
                std::string::npos)
          << error.what();
    }
  }
  EXPECT_EQ(trainer(1).Run(42).num_averaged, 4);

  path = TempPath("no_average.ckpt");
  trainer(-1).Run(42, 3);
  EXPECT_THROW(trainer(2).Run(42, 0), Error);
  EXPECT_EQ(trainer(3).Run(42).num_averaged, 2);
}

TEST_F(MaximumLikelihoodTrainerTest, RefusesAnAverageThatWouldNeverStart) {
  // Below -1, or at or after the last step (the run would save its last
  // weights while asked for their average).
  Rng init(4);
  EnergyNetwork network(TinyArchitecture(), init);
  for (int from : {-2, 2, 3}) {
    TrainerConfig config = ToyConfig("", 2);
    config.average_from_step = from;
    try {
      MaximumLikelihoodTrainer(
          config, network, ToyExamples(1, 3),
          [](int, Rng&) { return StartAt(Pose()); },
          [] { return Validation{}; });
      ADD_FAILURE() << "average_from_step " << from << " of 2 steps";
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find("average_from_step"),
                std::string::npos)
          << error.what();
    }
  }
}

}  // namespace
}  // namespace posesynth

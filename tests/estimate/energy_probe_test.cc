#include "posesynth/estimate/energy_probe.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../energy/one_channel_network_testing.h"
#include "../energy/synthetic_frame_testing.h"
#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/energy/channel_swap.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/energy/oracle_energy.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/scheme_ablation.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::NetworkReadingOnly;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

double AngleRad(const Pose& a, const Pose& b) {
  return SO3Log(a.rotation().transpose() * b.rotation()).norm();
}

TEST(PathPosesTest, RunsFromTheFirstPoseToTheSecondAtConstantSpeed) {
  const Pose from(SO3Exp(Eigen::Vector3d(0.1, -0.2, 0.3)),
                  Eigen::Vector3d(10, 20, 700));
  const Pose to(SO3Exp(Eigen::Vector3d(1.2, 0.4, -0.9)),
                Eigen::Vector3d(-50, 5, 900));
  const std::vector<Pose> path = PathPoses(from, to, 5);
  ASSERT_EQ(path.size(), 5u);
  EXPECT_NEAR(AngleRad(path.front(), from), 0.0, 1e-12);
  EXPECT_NEAR(AngleRad(path.back(), to), 0.0, 1e-9);
  EXPECT_NEAR((path.back().translation_mm() - to.translation_mm()).norm(), 0.0,
              1e-9);
  // A geodesic: each quarter turns a quarter of the whole angle.
  const double whole = AngleRad(from, to);
  for (int i = 1; i < 5; ++i) {
    EXPECT_NEAR(AngleRad(path[i - 1], path[i]), whole / 4, 1e-9) << i;
  }
  EXPECT_NEAR(
      (path[2].translation_mm() - Eigen::Vector3d(-20, 12.5, 800)).norm(), 0.0,
      1e-9);
}

TEST(PathPosesTest, RefusesFewerThanTwoPoints) {
  EXPECT_THROW(PathPoses(Pose(), Pose(), 1), Error);
}

TEST(AxisProfilePosesTest, MovesAlongOneScaledAxisAtATime) {
  Camera camera(572.4, 573.6, 325.3, 242.0, 640, 480);
  const Pose center(SO3Exp(Eigen::Vector3d(0.3, 0.1, -0.2)),
                    Eigen::Vector3d(30, -20, 800));
  const double diameter_mm = 100.0;
  const Vector6d steps = PixelScaleTangentSteps(camera, center, diameter_mm);
  const std::vector<double> offsets = {-2, 0, 3};
  const std::vector<Pose> poses =
      AxisProfilePoses(camera, center, diameter_mm, offsets);
  ASSERT_EQ(poses.size(), 18u);
  for (int axis = 0; axis < 6; ++axis) {
    for (size_t k = 0; k < offsets.size(); ++k) {
      const Pose& pose = poses[axis * offsets.size() + k];
      const double angle = AngleRad(pose, center);
      const double shift =
          (pose.translation_mm() - center.translation_mm()).norm();
      if (axis < 3) {
        // Ceres' quaternion tangent is half the rotation angle.
        EXPECT_NEAR(angle, 2 * std::abs(offsets[k]) * steps[axis], 1e-9);
        EXPECT_NEAR(shift, 0.0, 1e-9);
      } else {
        EXPECT_NEAR(angle, 0.0, 1e-9);
        EXPECT_NEAR(
            pose.translation_mm()[axis - 3] - center.translation_mm()[axis - 3],
            offsets[k] * steps[axis], 1e-9);
        EXPECT_NEAR(shift, std::abs(offsets[k]) * steps[axis], 1e-9);
      }
    }
  }
}

TEST(CountBelowTest, CountsStrictlyLowerEnergies) {
  EXPECT_EQ(CountBelow(1.0, {0.5, 1.0, 2.0, -3.0}), 2);
  EXPECT_EQ(CountBelow(-10.0, {0.5, 1.0}), 0);
  EXPECT_EQ(CountBelow(1.0, {}), 0);
}

TEST(DescribeProfileTest, FindsTheLowestSampleAndInteriorMinima) {
  const std::vector<double> offsets = {-3, -2, -1, 0, 1, 2, 3};
  const ProfileShape bowl = DescribeProfile(offsets, {9, 4, 1, 0, 1, 4, 9});
  EXPECT_EQ(bowl.argmin_offset, 0.0);
  EXPECT_EQ(bowl.interior_minima, 1);
  const ProfileShape rough = DescribeProfile(offsets, {5, 2, 3, 1, 2, 0.5, 4});
  EXPECT_EQ(rough.argmin_offset, 2.0);
  EXPECT_EQ(rough.interior_minima, 3);
  // A slope has its lowest sample at an end and no interior minimum.
  const ProfileShape slope = DescribeProfile(offsets, {7, 6, 5, 4, 3, 2, 1});
  EXPECT_EQ(slope.argmin_offset, 3.0);
  EXPECT_EQ(slope.interior_minima, 0);
  // Of equally low samples, the one nearest the truth: a flat profile is
  // lowest at 0, a flat floor from -3 to -1 at -1.
  EXPECT_EQ(DescribeProfile(offsets, {2, 2, 2, 2, 2, 2, 2}).argmin_offset, 0.0);
  EXPECT_EQ(DescribeProfile(offsets, {1, 1, 1, 3, 4, 5, 6}).argmin_offset,
            -1.0);
  EXPECT_THROW(DescribeProfile(offsets, {1, 2}), Error);
}

class ProbeInstanceTest : public ::testing::Test {
 protected:
  ProbeInstanceTest() : brachmann_(BrachmannEnergyConfig()) {
    SyntheticFrameOptions options;
    options.obj_id = 8;  // driller
    options.outlier_fraction = 0.4;
    options.seed = 21;
    frame_ = MakeSyntheticFrame(options);
    config_.hypotheses.num_hypotheses = 24;
    config_.refinement.inlier_num_refined = 3;
  }

  SyntheticFrame frame_;
  BrachmannEnergy brachmann_;
  OracleEnergy oracle_;
  PoseEstimatorConfig config_;
};

TEST_F(ProbeInstanceTest, TheTruthsOwnErrorRanksTheTruthFirst) {
  const PoseErrors errors(frame_.model);
  oracle_.SetTruth(&errors, frame_.truth);
  PoseEstimator by_oracle(config_, oracle_);
  PoseEstimator by_brachmann(config_, brachmann_);
  EnergyProbeOptions options;
  options.path_points = 6;
  options.profile_offsets_px = {-2, -1, 0, 1, 2};
  options.depth_shifts_px = {-3, 0, 3};
  const EnergyProbeRecord record =
      ProbeInstance(by_oracle, by_brachmann, frame_.observation(), frame_.truth,
                    errors, options, 7, AblationInstanceKey(1, 2, 0));
  EXPECT_EQ(record.truth_energy_a, 0.0);
  EXPECT_DOUBLE_EQ(record.truth_energy_b,
                   brachmann_.Evaluate(frame_.observation(), frame_.truth));
  for (const ProbedSearch* search : {&record.a, &record.b}) {
    ASSERT_TRUE(search->found);
    EXPECT_EQ(search->num_hypotheses, 24);
    EXPECT_EQ(search->num_candidates, 3 + 1);  // refined and the best
    ASSERT_EQ(search->path_energy_a.size(), 6u);
    ASSERT_EQ(search->path_energy_b.size(), 6u);
    ASSERT_EQ(search->path_error_diameters.size(), 6u);
    // The path starts at the truth and ends at the estimate.
    EXPECT_EQ(search->path_energy_a.front(), 0.0);
    EXPECT_DOUBLE_EQ(search->path_energy_b.front(), record.truth_energy_b);
    EXPECT_EQ(search->path_error_diameters.front(), 0.0);
    EXPECT_DOUBLE_EQ(search->path_energy_a.back(), search->estimate_energy_a);
    EXPECT_EQ(search->correct, search->path_error_diameters.back() < 0.1);
  }
  // Nothing is lower than the truth's own error of zero.
  EXPECT_EQ(record.a.truth_rank_hypotheses, 0);
  EXPECT_EQ(record.a.truth_rank_candidates, 0);
  // The oracle chooses its best correct hypothesis first, if it has one.
  if (record.a.best_correct_hypothesis_rank >= 0) {
    EXPECT_EQ(record.a.best_correct_hypothesis_rank, 0);
  }
  // The same hypotheses: each search's best correct one exists for both or
  // for neither.
  EXPECT_EQ(record.a.best_correct_hypothesis_rank >= 0,
            record.b.best_correct_hypothesis_rank >= 0);
  // Profiles: six axes of five offsets, the truth's energy at offset 0.
  ASSERT_EQ(record.profile_energy_a.size(), 30u);
  ASSERT_EQ(record.profile_energy_b.size(), 30u);
  for (int axis = 0; axis < 6; ++axis) {
    EXPECT_NEAR(record.profile_energy_a[axis * 5 + 2], 0.0, 1e-9);
    EXPECT_NEAR(record.profile_energy_b[axis * 5 + 2], record.truth_energy_b,
                1e-9);
    EXPECT_GT(record.profile_energy_a[axis * 5 + 0], 0.0);
    EXPECT_GT(record.profile_energy_a[axis * 5 + 4], 0.0);
  }
  // Depth shifts at the truth: the truth's own error ignores the depth;
  // Brachmann's energy is the truth's at shift 0 and rises either way.
  ASSERT_EQ(record.depth_shift_energy_a.size(), 3u);
  ASSERT_EQ(record.depth_shift_energy_b.size(), 3u);
  for (const double e : record.depth_shift_energy_a) EXPECT_EQ(e, 0.0);
  EXPECT_DOUBLE_EQ(record.depth_shift_energy_b[1], record.truth_energy_b);
  EXPECT_GT(record.depth_shift_energy_b[0], record.truth_energy_b);
  EXPECT_GT(record.depth_shift_energy_b[2], record.truth_energy_b);
}

TEST_F(ProbeInstanceTest, RefusesAnEstimatorWithASeparateSearchEnergy) {
  const PoseErrors errors(frame_.model);
  BrachmannEnergy search_energy{BrachmannEnergyConfig()};
  PoseEstimator cascade(config_, brachmann_, &search_energy);
  PoseEstimator plain(config_, brachmann_);
  EXPECT_THROW(ProbeInstance(cascade, plain, frame_.observation(), frame_.truth,
                             errors, {}, 7, 1),
               Error);
}

TEST_F(ProbeInstanceTest, ChannelSwapsOfACnnEnergyStartFromTheTruthsEnergy) {
  ConfigureAllocatorForTorch(2);
  CnnArchitecture architecture;
  architecture.input_size_px = 24;
  architecture.conv1 = architecture.conv2 = architecture.conv3 = 3;
  architecture.conv4 = architecture.fc1 = architecture.fc2 = 4;
  Rng rng(4);
  CnnEnergy cnn(std::make_shared<EnergyNetwork>(architecture, rng),
                CnnEnergyConfig());
  const PoseErrors errors(frame_.model);
  PoseEstimator by_cnn(config_, cnn);
  PoseEstimator by_brachmann(config_, brachmann_);
  EnergyProbeOptions options;
  options.profile_offsets_px = {-2, -1, 0, 1, 2};
  options.channel_swaps = true;
  const EnergyProbeRecord record =
      ProbeInstance(by_cnn, by_brachmann, frame_.observation(), frame_.truth,
                    errors, options, 7, AblationInstanceKey(1, 2, 0));
  // Six channels of six axes of five offsets; at offset 0 every channel is
  // the truth's own.
  ASSERT_EQ(record.channel_swap_energy_a.size(), 6u * 6 * 5);
  for (int c = 0; c < 6; ++c) {
    for (int axis = 0; axis < 6; ++axis) {
      EXPECT_NEAR(record.channel_swap_energy_a[(c * 6 + axis) * 5 + 2],
                  record.truth_energy_a,
                  1e-5 * (1 + std::abs(record.truth_energy_a)));
    }
  }
  // Brachmann's energy has no channels; swaps need the profiles' poses.
  EXPECT_THROW(ProbeInstance(by_brachmann, by_cnn, frame_.observation(),
                             frame_.truth, errors, options, 7, 1),
               Error);
  options.profile_offsets_px.clear();
  EXPECT_THROW(ProbeInstance(by_cnn, by_brachmann, frame_.observation(),
                             frame_.truth, errors, options, 7, 1),
               Error);
}

TEST_F(ProbeInstanceTest, SwapsAtTheEstimateMoveOneChannelEachWay) {
  // A network that reads channel c alone: moving c from the truth's input to
  // the estimate's gives the estimate's energy, moving any other channel the
  // truth's; moving channels from the estimate's input to the truth's the
  // other way round.
  ConfigureAllocatorForTorch(2);
  const PoseErrors errors(frame_.model);
  PoseEstimator by_brachmann(config_, brachmann_);
  EnergyProbeOptions options;
  options.estimate_channel_swaps = true;
  int channels_that_differ = 0;
  for (int c = 0; c < CnnEnergy::kNumChannels; ++c) {
    CnnEnergy cnn(NetworkReadingOnly(c), CnnEnergyConfig());
    PoseEstimator by_cnn(config_, cnn);
    const EnergyProbeRecord record =
        ProbeInstance(by_cnn, by_brachmann, frame_.observation(), frame_.truth,
                      errors, options, 7, AblationInstanceKey(1, 2, 0));
    ASSERT_TRUE(record.a.found);
    const double f_truth = record.truth_network_energy_a;
    const double f_estimate = record.estimate_network_energy_a;
    // No Brachmann term: the networks' energies are the energies.
    EXPECT_NEAR(f_truth, record.truth_energy_a, 1e-6 * (1 + std::abs(f_truth)));
    EXPECT_NEAR(f_estimate, record.a.estimate_energy_a,
                1e-6 * (1 + std::abs(f_estimate)));
    const double tolerance =
        1e-6 * (1 + std::abs(f_truth) + std::abs(f_estimate));
    channels_that_differ += std::abs(f_truth - f_estimate) > 100 * tolerance;
    ASSERT_EQ(record.swap_to_estimate_a.size(), 6u);
    ASSERT_EQ(record.swap_to_truth_a.size(), 6u);
    for (int s = 0; s < CnnEnergy::kNumChannels; ++s) {
      EXPECT_NEAR(record.swap_to_estimate_a[s], s == c ? f_estimate : f_truth,
                  tolerance)
          << "reads " << kCnnChannelNames[c] << ", moved "
          << kCnnChannelNames[s];
      EXPECT_NEAR(record.swap_to_truth_a[s], s == c ? f_truth : f_estimate,
                  tolerance)
          << "reads " << kCnnChannelNames[c] << ", moved "
          << kCnnChannelNames[s];
    }
    // Setting the probability or the coordinates changes nothing for a
    // network that does not read them.
    if (c != 4) {
      EXPECT_NEAR(record.truth_probability_inside_energy_a, f_truth, tolerance);
      EXPECT_NEAR(record.estimate_probability_inside_energy_a, f_estimate,
                  tolerance);
      EXPECT_NEAR(record.truth_exact_probability_energy_a, f_truth, tolerance);
    }
    if (c != 5) {
      EXPECT_NEAR(record.truth_exact_coordinates_energy_a, f_truth, tolerance);
    }
  }
  // The estimate differs from the truth in what most networks read.
  EXPECT_GE(channels_that_differ, 3);
  // Brachmann's energy has no channels.
  EXPECT_THROW(ProbeInstance(by_brachmann, by_brachmann, frame_.observation(),
                             frame_.truth, errors, options, 7, 1),
               Error);
}

TEST(ProbeCsvTest, OneRowPerInstancePathPointAndProfileSample) {
  EnergyProbeRecord record;
  record.scene_id = 3;
  record.im_id = 4;
  record.obj_id = 8;
  record.a.found = true;
  record.a.path_energy_a = {0, 1, 2};
  record.a.path_energy_b = {0, 2, 1};
  record.a.path_error_diameters = {0, 0.5, 1};
  record.profile_energy_a.assign(12, 1.0);
  record.profile_energy_b.assign(12, 2.0);
  auto lines = [](const std::string& text) {
    return std::count(text.begin(), text.end(), '\n');
  };
  EXPECT_EQ(lines(ProbeInstancesCsv({record, record})), 3);
  // Search a has a path of 3; search b found nothing.
  const std::string paths = ProbePathsCsv({record});
  EXPECT_EQ(lines(paths), 1 + 3);
  EXPECT_NE(paths.find("3,4,0,8,a,0.5,1,2,0.5"), std::string::npos) << paths;
  const std::string profiles = ProbeProfilesCsv({record}, {-1, 1});
  EXPECT_EQ(lines(profiles), 1 + 12);
  EXPECT_NE(profiles.find("3,4,0,8,tz,1,1,2"), std::string::npos) << profiles;
  record.depth_shift_energy_a = {5, 6};
  record.depth_shift_energy_b = {7, 8};
  const std::string shifts = ProbeDepthShiftsCsv({record}, {-2, 2});
  EXPECT_EQ(lines(shifts), 1 + 2);
  EXPECT_NE(shifts.find("3,4,0,8,2,6,8"), std::string::npos) << shifts;
  // Six channels of six axes of two offsets; the last is coordinates, tz, 1.
  for (int i = 0; i < 72; ++i) record.channel_swap_energy_a.push_back(i);
  const std::string swaps = ProbeChannelSwapsCsv({record}, {-1, 1});
  EXPECT_EQ(lines(swaps), 1 + 72);
  EXPECT_NE(swaps.find("3,4,0,8,coordinates,tz,1,71"), std::string::npos)
      << swaps;
  EXPECT_NE(swaps.find("3,4,0,8,observed_depth,rx,-1,0"), std::string::npos)
      << swaps;
  // Swaps at the estimate: one row for the record that holds them.
  EnergyProbeRecord at_estimate = record;
  at_estimate.truth_network_energy_a = 2;
  at_estimate.estimate_network_energy_a = 1;
  at_estimate.swap_to_estimate_a = {10, 11, 12, 13, 14, 15};
  at_estimate.swap_to_truth_a = {20, 21, 22, 23, 24, 25};
  at_estimate.truth_probability_inside_energy_a = 30;
  at_estimate.estimate_probability_inside_energy_a = 31;
  at_estimate.truth_exact_probability_energy_a = 32;
  at_estimate.truth_exact_coordinates_energy_a = 33;
  const std::string estimate_swaps =
      ProbeEstimateSwapsCsv({record, at_estimate});
  EXPECT_EQ(lines(estimate_swaps), 1 + 1);
  EXPECT_NE(
      estimate_swaps.find("truth_exact_coordinates\n3,4,0,8,1,0,2,1,10,11,"
                          "12,13,14,15,20,21,22,23,24,25,30,31,32,33\n"),
      std::string::npos)
      << estimate_swaps;
}

}  // namespace
}  // namespace posesynth

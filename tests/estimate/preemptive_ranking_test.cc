#include "posesynth/estimate/preemptive_ranking.h"

#include <gtest/gtest.h>

#include "../energy/synthetic_frame_testing.h"
#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"
#include "posesynth/estimate/hypothesis_generator.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

bool SamePose(const Pose& a, const Pose& b) {
  return a.rotation() == b.rotation() &&
         a.translation_mm() == b.translation_mm();
}

// The truth shifted by `offset_mm` along x.
Pose Shifted(const Pose& truth, double offset_mm) {
  return Pose(truth.rotation(),
              truth.translation_mm() + Eigen::Vector3d(offset_mm, 0, 0));
}

// An exact synthetic frame of object 6 and its correspondence sampler.
class PreemptiveRankingTest : public ::testing::Test {
 protected:
  static SyntheticFrameOptions Options() {
    SyntheticFrameOptions options;
    options.obj_id = 6;
    return options;
  }

  const SyntheticFrame frame_ = MakeSyntheticFrame(Options());
  const Observation observation_ = frame_.observation();
  const CorrespondenceSampler sampler_{observation_, 0.5, 2.0};
};

// With exact correspondences, consensus falls with the distance from the
// truth: of the truth shifted by 400, 0, 100, 8 and 40 mm, the two kept are
// the truth and the 8 mm shift, in that order.
TEST_F(PreemptiveRankingTest, KeepsThePosesOfMostConsensusFirst) {
  const std::vector<Pose> poses = {
      Shifted(frame_.truth, 400), frame_.truth, Shifted(frame_.truth, 100),
      Shifted(frame_.truth, 8), Shifted(frame_.truth, 40)};
  PreemptiveRankingConfig config;
  config.keep = 2;
  Rng rng(7);
  const std::vector<Pose> kept =
      KeepMostConsistent(poses, sampler_, config, rng);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_TRUE(SamePose(kept[0], poses[1]));
  EXPECT_TRUE(SamePose(kept[1], poses[3]));
}

// Off (keep 0) or keeping as many as there are: the poses unchanged, and
// no random number drawn.
TEST_F(PreemptiveRankingTest, KeepsEverythingWhenOffOrNotFewer) {
  const std::vector<Pose> poses = {Shifted(frame_.truth, 400), frame_.truth};
  for (const int keep : {0, 2, 3}) {
    PreemptiveRankingConfig config;
    config.keep = keep;
    Rng rng(7);
    const std::vector<Pose> kept =
        KeepMostConsistent(poses, sampler_, config, rng);
    ASSERT_EQ(kept.size(), 2u) << "keep " << keep;
    EXPECT_TRUE(SamePose(kept[0], poses[0]));
    EXPECT_TRUE(SamePose(kept[1], poses[1]));
    EXPECT_EQ(rng.Uniform(), Rng(7).Uniform()) << "keep " << keep;
  }
}

TEST_F(PreemptiveRankingTest, RejectsBadConfig) {
  Rng rng(1);
  for (const auto& [keep, samples, inlier_mm] :
       {std::tuple<int, int, double>{-1, 100, 20.0},
        {1, 0, 20.0},
        {1, 100, 0.0}}) {
    PreemptiveRankingConfig config;
    config.keep = keep;
    config.num_samples = samples;
    config.inlier_mm = inlier_mm;
    EXPECT_THROW(
        KeepMostConsistent({frame_.truth, frame_.truth}, sampler_, config, rng),
        Error);
  }
}

// In GenerateHypotheses: 210 drawn, the 30 of most consensus returned, and
// these hold more of the poses near the truth than 30 of the 210 would by
// chance (half the correspondences are outliers).
TEST(PreemptiveRankingInGenerationTest, KeepsTheConsistentOnes) {
  SyntheticFrameOptions options;
  options.obj_id = 6;
  options.outlier_fraction = 0.5;
  const SyntheticFrame frame = MakeSyntheticFrame(options);
  HypothesisConfig config;
  Rng all_rng(4);
  const Hypotheses all =
      GenerateHypotheses(frame.observation(), config, all_rng);
  config.preemptive.keep = 30;
  Rng rng(4);
  const Hypotheses kept = GenerateHypotheses(frame.observation(), config, rng);
  ASSERT_EQ(all.poses.size(), 210u);
  ASSERT_EQ(kept.poses.size(), 30u);
  const auto near_truth = [&frame](const std::vector<Pose>& poses) {
    int count = 0;
    for (const Pose& pose : poses) {
      count +=
          RotationAngleBetween(pose.rotation(), frame.truth.rotation()) <
              5.0 * M_PI / 180 &&
          (pose.translation_mm() - frame.truth.translation_mm()).norm() < 10.0;
    }
    return count;
  };
  const double share_all =
      static_cast<double>(near_truth(all.poses)) / all.poses.size();
  const double share_kept =
      static_cast<double>(near_truth(kept.poses)) / kept.poses.size();
  EXPECT_GT(share_kept, share_all + 0.2)
      << share_kept << " of the kept, " << share_all << " of all";
}

}  // namespace
}  // namespace posesynth

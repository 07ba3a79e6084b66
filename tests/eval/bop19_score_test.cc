// ScoreBop19 on hand-made error tables: recalls at each threshold and their
// means, the greedy matching in decreasing score with strict thresholds,
// instances visible less than 10% left out, a target without estimates
// counted, MSPD's thresholds scaled with the image width.

#include "posesynth/eval/bop19_score.h"

#include <gtest/gtest.h>

namespace posesynth {
namespace {

PairErrors Errors(double vsd, double mssd_mm, double mspd_px) {
  PairErrors pair;
  pair.vsd.assign(10, vsd);
  pair.mssd_mm = mssd_mm;
  pair.mspd_px = mspd_px;
  return pair;
}

TargetErrors OneInstance(double vsd, double mssd_mm, double mspd_px) {
  TargetErrors target;
  target.obj_id = 5;
  target.diameter_mm = 100.0;
  target.gt_index = {0};
  target.gt_valid = {true};
  target.scores = {1.0};
  target.errors = {{Errors(vsd, mssd_mm, mspd_px)}};
  return target;
}

TEST(Bop19ScoreTest, RecallsAtEachThresholdAndTheirMeans) {
  // MSSD 12 mm = 0.12 d: correct from 0.15 on (8 of 10); MSPD 12 px from 15
  // px on (8 of 10); VSD 0.3 at every tau: correct from 0.35 on (4 of 10).
  const Bop19Score score = ScoreBop19({OneInstance(0.3, 12.0, 12.0)}, {});
  EXPECT_EQ(score.all.num_targets, 1);
  EXPECT_DOUBLE_EQ(score.all.mssd.average_recall, 0.8);
  EXPECT_DOUBLE_EQ(score.all.mspd.average_recall, 0.8);
  EXPECT_DOUBLE_EQ(score.all.vsd.average_recall, 0.4);
  EXPECT_EQ(score.all.vsd.recalls.size(), 100u);
  EXPECT_DOUBLE_EQ(score.all.vsd_over_taus.recalls[6], 1.0);  // 0.35
  EXPECT_DOUBLE_EQ(score.all.vsd_over_taus.recalls[5], 0.0);  // 0.30
  EXPECT_DOUBLE_EQ(score.all.ar, (0.4 + 0.8 + 0.8) / 3.0);
  EXPECT_DOUBLE_EQ(score.objects.at(5).ar, score.all.ar);
}

TEST(Bop19ScoreTest, ThresholdsAreStrict) {
  // MSSD exactly 0.1 d is not below 0.1 d.
  const Bop19Score score = ScoreBop19({OneInstance(0.0, 10.0, 0.0)}, {});
  EXPECT_DOUBLE_EQ(score.all.mssd.recalls[1], 0.0);
  EXPECT_DOUBLE_EQ(score.all.mssd.recalls[2], 1.0);
}

TEST(Bop19ScoreTest, MspdThresholdsScaleWithTheImageWidth) {
  TargetErrors target = OneInstance(0.0, 0.0, 12.0);
  target.image_width = 1280;  // thresholds 10, 20, ..., 100 px
  EXPECT_DOUBLE_EQ(ScoreBop19({target}, {}).all.mspd.average_recall, 0.9);
}

TEST(Bop19ScoreTest, GreedyMatchingInDecreasingScore) {
  // Two instances, two estimates: A (score 0.9) is 10 and 5 mm from them,
  // B (0.5) 6 and 30 mm. At 0.07 d, A takes instance 1 (its lowest) and B
  // instance 0; at 0.05 d neither matches; at 0.1 d both.
  TargetErrors target;
  target.diameter_mm = 100.0;
  target.gt_index = {0, 1};
  target.gt_valid = {true, true};
  target.scores = {0.9, 0.5};
  target.errors = {{Errors(0, 10, 0), Errors(0, 5, 0)},
                   {Errors(0, 6, 0), Errors(0, 30, 0)}};
  Bop19Thresholds thresholds;
  thresholds.mssd_correct = {0.05, 0.07, 0.1};
  const Bop19Score score = ScoreBop19({target}, thresholds);
  EXPECT_EQ(score.all.mssd.recalls, (std::vector<double>{0.0, 1.0, 1.0}));
  // Had B the higher score, at 0.07 d it would take instance 0 and A
  // instance 1: the same count. With A's errors swapped, A takes instance 0
  // (5 mm) at 0.07 d and B finds nothing left below: half.
  target.errors = {{Errors(0, 5, 0), Errors(0, 10, 0)},
                   {Errors(0, 6, 0), Errors(0, 30, 0)}};
  EXPECT_EQ(ScoreBop19({target}, thresholds).all.mssd.recalls,
            (std::vector<double>{0.0, 0.5, 0.5}));
}

TEST(Bop19ScoreTest, HiddenInstancesAreNoTargetsAndMissingEstimatesCount) {
  TargetErrors hidden = OneInstance(0.0, 0.0, 0.0);
  hidden.gt_valid = {false};  // visible less than 10%: not counted
  TargetErrors unanswered = OneInstance(0.0, 0.0, 0.0);
  unanswered.scores.clear();
  unanswered.errors.clear();
  const Bop19Score score = ScoreBop19(
      {OneInstance(0.0, 0.0, 0.0), hidden, unanswered}, Bop19Thresholds());
  EXPECT_EQ(score.all.num_targets, 2);
  EXPECT_DOUBLE_EQ(score.all.ar, 0.5);
  EXPECT_DOUBLE_EQ(ScoreBop19({}, {}).all.ar, 0.0);
}

}  // namespace
}  // namespace posesynth

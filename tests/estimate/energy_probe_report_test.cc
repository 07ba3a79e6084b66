#include "posesynth/estimate/energy_probe_report.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TEST(DescribePathTest, TellsASlopeFromABarrier) {
  const PathShape slope = DescribePath({5, 4, 4, 1});
  EXPECT_TRUE(slope.descends);
  EXPECT_FALSE(slope.barrier);
  const PathShape barrier = DescribePath({1, 3, 2, 0});
  EXPECT_FALSE(barrier.descends);
  EXPECT_TRUE(barrier.barrier);
  // Rising to the end: neither.
  const PathShape rise = DescribePath({0, 1, 2});
  EXPECT_FALSE(rise.descends);
  EXPECT_FALSE(rise.barrier);
}

// A wrong search whose estimate is `rotation_deg` off, of energy `estimate`
// against the truth's `truth` along a path of three poses.
ProbedSearch Wrong(double rotation_deg, double truth, double middle,
                   double estimate, int correct_rank) {
  ProbedSearch search;
  search.found = true;
  search.rotation_error_deg = rotation_deg;
  search.truth_rank_candidates = 2;
  search.best_correct_hypothesis_rank = correct_rank;
  search.path_energy_a = search.path_energy_b = {truth, middle, estimate};
  search.estimate_energy_a = search.estimate_energy_b = estimate;
  return search;
}

ProbedSearch Right() {
  ProbedSearch search;
  search.found = true;
  search.correct = true;
  return search;
}

TEST(SummariseProbeTest, GroupsByOcclusionAndByWhichSearchIsRight) {
  std::vector<EnergyProbeRecord> records(4);
  // Unoccluded, only b right; a's miss is the energy's (the estimate is
  // lower than the truth, down a slope).
  records[0].visib_fract = 0.95;
  records[0].truth_energy_a = 3.0;
  records[0].a = Wrong(150, 3.0, 2.0, 1.0, -1);
  records[0].b = Right();
  // Unoccluded, both wrong; a's miss is the search's (the truth is lower,
  // behind a barrier) with a correct hypothesis available.
  records[1].visib_fract = 0.9;
  records[1].truth_energy_a = 0.0;
  records[1].truth_energy_b = 0.0;
  records[1].a = Wrong(30, 0.0, 5.0, 1.0, 4);
  records[1].b = Wrong(10, 0.0, 5.0, 1.0, 0);
  // Occluded, only a right.
  records[2].visib_fract = 0.3;
  records[2].a = Right();
  records[2].b = Wrong(90, 0.0, 5.0, 1.0, -1);
  // Occluded, both right.
  records[3].visib_fract = 0.5;
  records[3].a = Right();
  records[3].b = Right();

  const std::vector<ProbeGroupRow> rows = SummariseProbe(records, 0.2);
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0].group, "all");
  EXPECT_EQ(rows[0].instances, 4);
  EXPECT_EQ(rows[0].a.wrong, 2);
  EXPECT_EQ(rows[0].b.wrong, 2);
  EXPECT_EQ(rows[0].a.truth_lower, 1);
  EXPECT_EQ(rows[0].a.correct_hypothesis_available, 1);
  EXPECT_EQ(rows[0].a.path_descends, 1);
  EXPECT_EQ(rows[0].a.path_barrier, 1);
  EXPECT_DOUBLE_EQ(rows[0].a.median_rotation_error_deg, 90.0);
  EXPECT_DOUBLE_EQ(rows[0].a.median_truth_rank_candidates, 2.0);

  EXPECT_EQ(rows[1].group, "occl < 20%, only a right");
  EXPECT_EQ(rows[1].instances, 0);
  EXPECT_EQ(rows[2].group, "occl < 20%, only b right");
  EXPECT_EQ(rows[2].instances, 1);
  EXPECT_EQ(rows[2].a.wrong, 1);
  EXPECT_EQ(rows[2].a.truth_lower, 0);
  EXPECT_EQ(rows[3].group, "occl < 20%, both wrong");
  EXPECT_EQ(rows[3].instances, 1);
  EXPECT_EQ(rows[3].b.correct_hypothesis_available, 1);
  EXPECT_EQ(rows[4].group, "occl >= 20%, only a right");
  EXPECT_EQ(rows[4].instances, 1);
  EXPECT_EQ(rows[4].b.wrong, 1);
  EXPECT_EQ(rows[5].instances, 0);
  EXPECT_EQ(rows[6].instances, 0);

  const std::string table = ProbeGroupTable(rows, "cnn", "brachmann");
  EXPECT_NE(table.find("a = cnn, b = brachmann"), std::string::npos);
  EXPECT_NE(table.find("occl >= 20%, both wrong"), std::string::npos);
}

TEST(ProbeProfileTableTest, MedianOffsetOfTheLowestSample) {
  const std::vector<double> offsets = {-1, 0, 1};
  EnergyProbeRecord centred, shifted;
  for (int axis = 0; axis < 6; ++axis) {
    for (const double e : {1.0, 0.0, 1.0}) {
      centred.profile_energy_a.push_back(e);
      centred.profile_energy_b.push_back(e);
    }
    for (const double e : {2.0, 1.0, 0.0}) {
      shifted.profile_energy_a.push_back(e);
      shifted.profile_energy_b.push_back(-e);
    }
  }
  const std::string table =
      ProbeProfileTable({centred, shifted, centred}, offsets, "f", "E_B");
  EXPECT_NE(table.find("3 instances"), std::string::npos) << table;
  // f: lowest at 0, 1, 0 -> median 0, 2 of 3 at the truth, 1/3 minima.
  EXPECT_NE(table.find("f                |  0.0  0.67   0.67"),
            std::string::npos)
      << table;
  // E_B: lowest at 0, -1, 0.
  EXPECT_NE(table.find("E_B              |  0.0  0.67   0.67"),
            std::string::npos)
      << table;
}

TEST(ProbeDepthShiftTableTest, MediansOfBehindMinusInFront) {
  // Shifts -1, 0, 1 and tz profiles at -1, 0, 1: per instance E(+1) - E(-1)
  // of the shifts and E(tz -1) - E(tz +1) of the profile.
  const std::vector<double> shifts = {-1, 0, 1}, offsets = {-1, 0, 1};
  auto record = [](double shift_asymmetry, double pose_asymmetry) {
    EnergyProbeRecord r;
    r.depth_shift_energy_a = {0.0, 0.0, shift_asymmetry};
    r.depth_shift_energy_b = {shift_asymmetry, 0.0, 0.0};
    r.profile_energy_a.assign(18, 0.0);
    r.profile_energy_b.assign(18, 0.0);
    r.profile_energy_a[15] = pose_asymmetry;  // tz at -1
    return r;
  };
  const std::string table = ProbeDepthShiftTable(
      {record(1.0, 4.0), record(2.0, 5.0), record(9.0, 6.0)}, shifts, offsets,
      "f", "E_B");
  EXPECT_NE(table.find("3 instances"), std::string::npos) << table;
  EXPECT_NE(table.find("k=1"), std::string::npos) << table;
  EXPECT_NE(table.find("f                |       2.000  5.000"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("E_B              |      -2.000  0.000"),
            std::string::npos)
      << table;
}

TEST(ProbeChannelSwapTableTest, OffsetsOfTheLowestSampleAndTzAsymmetry) {
  // Offsets -1, 0, 1. f's own profiles are lowest at the truth on every
  // axis; with the observed depth moved alone the tz profile is lowest at +1
  // (E(-1) - E(+1) = 3), every other profile at the truth.
  const std::vector<double> offsets = {-1, 0, 1};
  EnergyProbeRecord r;
  r.profile_energy_a.assign(18, 1.0);
  r.profile_energy_b.assign(18, 1.0);
  for (int axis = 0; axis < 6; ++axis) r.profile_energy_a[axis * 3 + 1] = 0.0;
  for (int c = 0; c < 6; ++c) {
    for (int axis = 0; axis < 6; ++axis) {
      const bool moved = c == 0 && axis == 5;
      for (const double e : moved ? std::vector<double>{3.0, 1.0, 0.0}
                                  : std::vector<double>{1.0, 0.0, 1.0}) {
        r.channel_swap_energy_a.push_back(e);
      }
    }
  }
  EnergyProbeRecord no_swaps = r;  // left out of the table
  no_swaps.channel_swap_energy_a.clear();
  const std::string table =
      ProbeChannelSwapTable({r, r, no_swaps}, offsets, "f");
  EXPECT_NE(table.find("channels of f, 2 instances"), std::string::npos)
      << table;
  EXPECT_NE(table.find("all channels       0.00   0.00   0.00   0.00   0.00"
                       "   0.00 |    0.000"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("observed_depth     0.00   0.00   0.00   0.00   0.00"
                       "   1.00 |    3.000"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("coordinates        0.00   0.00   0.00   0.00   0.00"
                       "   0.00 |    0.000"),
            std::string::npos)
      << table;
}

TEST(ProbeEstimateSwapTableTest, SharesOfThePreferenceEachChannelCarries) {
  // f(truth) = 3, f(estimate) = 1: a gap of 2. Moved alone to the
  // estimate's, the probability lowers the truth to 1 (all the gap) and the
  // coordinates to 2 (half); moved alone to the truth's, the probability
  // raises the estimate to 4 (above the truth: it undoes the choice).
  EnergyProbeRecord r;
  r.truth_network_energy_a = 3;
  r.estimate_network_energy_a = 1;
  r.swap_to_estimate_a = {3, 3, 3, 3, 1, 2};
  r.swap_to_truth_a = {1, 1, 1, 1, 4, 2};
  EnergyProbeRecord correct = r;  // a correct estimate: left out
  correct.a.correct = true;
  EnergyProbeRecord truth_lower = r;  // f prefers the truth: left out
  truth_lower.estimate_network_energy_a = 5;
  EnergyProbeRecord no_swaps = r;  // not asked for: left out
  no_swaps.swap_to_truth_a.clear();
  const std::string table =
      ProbeEstimateSwapTable({r, correct, truth_lower, no_swaps}, "f");
  EXPECT_NE(table.find("channels of f at its 1 wrong estimates"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("observed_depth       0.00        0.00       0"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("probability          1.00        1.50       1"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("coordinates          0.50        0.50       0"),
            std::string::npos)
      << table;
  EXPECT_NE(ProbeEstimateSwapTable({correct}, "f")
                .find("probability"
                      "             -"),
            std::string::npos);
}

TEST(DrawProbeTest, DrawsCurvesOnWhite) {
  const std::vector<double> offsets = {-1, 0, 1};
  EnergyProbeRecord record;
  record.profile_energy_a.assign(18, 0.0);
  record.profile_energy_b.assign(18, 0.0);
  for (int axis = 0; axis < 6; ++axis) {
    record.profile_energy_a[axis * 3] = record.profile_energy_a[axis * 3 + 2] =
        1.0;
  }
  record.a = Wrong(100, 0.0, 2.0, 1.0, -1);
  record.b = Right();
  const cv::Mat profiles = DrawProbeProfiles({record}, offsets, "f", "E_B");
  const cv::Mat paths = DrawProbePaths({record}, "f", "E_B");
  for (const cv::Mat& image : {profiles, paths}) {
    ASSERT_EQ(image.type(), CV_8UC3);
    cv::Mat gray;
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    EXPECT_GT(image.total() - cv::countNonZero(gray == 255), 1000u);
  }
  EXPECT_THROW(DrawProbeProfiles({record}, {0}, "f", "E_B"), Error);
}

}  // namespace
}  // namespace posesynth

#include "posesynth/estimate/estimation_timing.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace posesynth {
namespace {

InstanceEstimate Instance(int im_id, double forest_s, double hypotheses_s,
                          double scoring_s, double refinement_s,
                          int64_t evaluations) {
  InstanceEstimate instance;
  instance.estimated = true;
  instance.result.scene_id = 1;
  instance.result.im_id = im_id;
  instance.result.obj_id = 5;
  instance.result.score = -0.25;
  instance.forest_s = forest_s;
  instance.stats.hypotheses_s = hypotheses_s;
  instance.stats.scoring_s = scoring_s;
  instance.stats.refinement_s = refinement_s;
  instance.stats.energy_evaluations = evaluations;
  instance.stats.renders = 2 * evaluations;
  return instance;
}

// Three estimates on two images, and an instance without estimate, which
// counts nowhere.
std::vector<InstanceEstimate> ThreeEstimates() {
  InstanceEstimate failed = Instance(3, 9.0, 9.0, 9.0, 9.0, 900);
  failed.estimated = false;
  return {Instance(1, 0.5, 1.0, 2.0, 3.0, 10),
          Instance(1, 0.5, 2.0, 4.0, 6.0, 30), failed,
          Instance(2, 0.25, 3.0, 6.0, 9.0, 20)};
}

TEST(EstimationTimingTest, MediansPercentilesAndTotalsOverTheEstimates) {
  const EstimationTimingSummary summary = SummarizeTiming(ThreeEstimates());
  EXPECT_EQ(summary.estimates, 3);
  EXPECT_DOUBLE_EQ(summary.hypotheses_s.median, 2.0);
  EXPECT_DOUBLE_EQ(summary.hypotheses_s.p90, 2.8);  // 2 + 0.8 (3 - 2)
  EXPECT_DOUBLE_EQ(summary.hypotheses_s.total, 6.0);
  EXPECT_DOUBLE_EQ(summary.scoring_s.total, 12.0);
  EXPECT_DOUBLE_EQ(summary.refinement_s.median, 6.0);
  EXPECT_DOUBLE_EQ(summary.energy_evaluations.median, 20.0);
  EXPECT_DOUBLE_EQ(summary.energy_evaluations.total, 60.0);
  EXPECT_DOUBLE_EQ(summary.renders.total, 120.0);
  // Per estimate: its frame's forest and its own stages.
  EXPECT_DOUBLE_EQ(summary.total_s.median, 12.5);
  // The forest ran once on each of the two images.
  EXPECT_DOUBLE_EQ(summary.forest_s.median, 0.5);
  EXPECT_DOUBLE_EQ(summary.forest_s.total, 0.75);
  EXPECT_DOUBLE_EQ(SummarizeTiming({}).total_s.median, 0.0);
}

TEST(EstimationTimingTest, TableInMillisecondsAndOneCsvLinePerEstimate) {
  const std::string table = TimingTable(SummarizeTiming(ThreeEstimates()));
  EXPECT_NE(table.find("median"), std::string::npos) << table;
  EXPECT_NE(table.find("hypotheses (ms)"), std::string::npos) << table;
  EXPECT_NE(table.find("2000.0"), std::string::npos) << table;  // median
  EXPECT_NE(table.find("6000.0"), std::string::npos) << table;  // total

  std::istringstream csv(TimingCsv(ThreeEstimates()));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "scene_id,im_id,obj_id,energy,forest_s,hypotheses_s,scoring_s,"
            "refinement_s,hypothesis_attempts,energy_evaluations,renders,"
            "search_evaluations,search_renders");
  std::getline(csv, line);
  EXPECT_EQ(line, "1,1,5,0.25,0.5,1,2,3,0,10,20,0,0");
  int lines = 1;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 3);
}

}  // namespace
}  // namespace posesynth

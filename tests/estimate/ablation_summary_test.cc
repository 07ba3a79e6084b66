#include "posesynth/estimate/ablation_summary.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

AblationRecord Record(const std::string& scheme, int obj_id, bool correct,
                      double estimate_energy, double truth_energy,
                      double seconds) {
  AblationRecord r;
  r.scheme = scheme;
  r.obj_id = obj_id;
  r.correct = correct;
  r.estimate_energy = estimate_energy;
  r.truth_energy = truth_energy;
  r.seconds = seconds;
  r.rotation_error_deg = correct ? 1.0 : 30.0;
  r.translation_error_mm = correct ? 2.0 : 50.0;
  r.energy_evaluations = 100;
  return r;
}

TEST(AblationSummaryTest, SplitsWrongEstimatesIntoOptimiserAndEnergyFailures) {
  const std::vector<AblationRecord> records = {
      Record("a", 1, true, 0.1, 0.2, 1.0),
      Record("a", 1, false, 0.5, 0.3, 2.0),  // E(gt) lower: optimiser
      Record("a", 2, false, 0.2, 0.4, 3.0),  // E(gt) higher: energy
      Record("a", 2, false, 0.2, 0.2, 4.0),  // equal: energy
      Record("b", 1, true, 0.1, 0.2, 5.0),
      Record("b", 2, true, 0.1, 0.2, 7.0),
  };
  const std::vector<AblationRow> rows = SummariseAblation(records, {"a", "b"});
  ASSERT_EQ(rows.size(), 2u);
  const AblationRow& a = rows[0];
  EXPECT_EQ(a.scheme, "a");
  EXPECT_EQ(a.instances, 4);
  EXPECT_EQ(a.wrong, 3);
  EXPECT_EQ(a.optimiser_failures, 1);
  EXPECT_EQ(a.energy_failures, 2);
  EXPECT_DOUBLE_EQ(a.percent_correct.at(1), 50.0);
  EXPECT_DOUBLE_EQ(a.percent_correct.at(2), 0.0);
  EXPECT_DOUBLE_EQ(a.mean_percent_correct, 25.0);
  EXPECT_DOUBLE_EQ(a.median_seconds, 2.5);
  EXPECT_DOUBLE_EQ(a.mean_rotation_error_deg, (1.0 + 3 * 30.0) / 4);
  const AblationRow& b = rows[1];
  EXPECT_EQ(b.wrong, 0);
  EXPECT_DOUBLE_EQ(b.mean_percent_correct, 100.0);
  EXPECT_DOUBLE_EQ(b.median_seconds, 6.0);

  const std::string csv = AblationCsv(rows);
  EXPECT_NE(csv.find("a,50,0,25,"), std::string::npos) << csv;
  EXPECT_NE(AblationJson(rows).find("\"optimiser_failures\": 1"),
            std::string::npos);
  EXPECT_NE(AblationTable(rows).find("obj2"), std::string::npos);
}

TEST(AblationSummaryTest, RejectsUnknownOrEmptySchemes) {
  const std::vector<AblationRecord> records = {
      Record("a", 1, true, 0.1, 0.2, 1.0)};
  EXPECT_THROW(SummariseAblation(records, {"a", "b"}), Error);
  EXPECT_THROW(SummariseAblation(records, {"c"}), Error);
}

TEST(AblationSummaryTest, RecordsCsvHasOneLinePerRecordInOrder) {
  const std::string csv =
      AblationRecordsCsv({Record("a", 1, true, 0.1, 0.2, 1.5),
                          Record("b", 2, false, 0.5, 0.25, 3.0)});
  EXPECT_EQ(csv,
            "scheme,obj_id,correct,rotation_error_deg,translation_error_mm,"
            "seconds,energy_evaluations,estimate_energy,truth_energy\n"
            "a,1,1,1,2,1.5,100,0.1,0.2\n"
            "b,2,0,30,50,3,100,0.5,0.25\n");
}

}  // namespace
}  // namespace posesynth

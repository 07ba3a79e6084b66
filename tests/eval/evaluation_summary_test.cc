#include "posesynth/eval/evaluation_summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "lmo_perturbed_results.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

EvaluationSummary PerturbedSummary() {
  EvaluationOptions options;
  options.obj_ids = kPerturbedObjects;
  return Summarize(EvaluatePoseEstimates(BopDataset(kLmoRoot),
                                         PerturbedLmoEstimates(), options));
}

TEST(EvaluationSummaryTest, OcclusionBinsOfTenPercent) {
  EXPECT_EQ(OcclusionBin(1.0), 0);
  EXPECT_EQ(OcclusionBin(0.95), 0);
  EXPECT_EQ(OcclusionBin(0.9), 1);  // 1 - 0.9 = 0.0999...98 belongs to 10%
  EXPECT_EQ(OcclusionBin(0.85), 1);
  EXPECT_EQ(OcclusionBin(0.35), 6);
  EXPECT_EQ(OcclusionBin(0.05), 9);
  EXPECT_EQ(OcclusionBin(0.0), 9);  // fully occluded: the last bin
  EXPECT_EQ(OcclusionBin(std::nan("")), -1);
}

// The bundled LM-O frames with the perturbed estimates (see
// lmo_perturbed_results.h): 2 of 3 correct for objects 1, 5 and 10, none of
// 3 for object 6; the bins from the real visib_fract values.
TEST(EvaluationSummaryTest, PerturbedGroundTruthOnRealLmoFrames) {
  const EvaluationSummary summary = PerturbedSummary();
  ASSERT_EQ(summary.by_object.size(), 4u);
  for (int obj_id : {1, 5, 10}) {
    EXPECT_EQ(summary.by_object.at(obj_id).num_correct, 2) << obj_id;
    EXPECT_EQ(summary.by_object.at(obj_id).num_instances, 3) << obj_id;
  }
  EXPECT_EQ(summary.by_object.at(6).num_correct, 0);
  EXPECT_NEAR(summary.by_object.at(1).PercentCorrect(), 200.0 / 3.0, 1e-12);
  EXPECT_NEAR(summary.mean_over_objects_percent, 50.0, 1e-12);
  EXPECT_EQ(summary.all_instances.num_correct, 6);
  EXPECT_EQ(summary.all_instances.num_instances, 12);
  EXPECT_EQ(summary.num_missing_estimates, 3);
  EXPECT_EQ(summary.num_unknown_visibility, 0);
  EXPECT_EQ(summary.num_unmatched_estimates, 1);
  EXPECT_EQ(summary.num_ignored_estimates, 2);
  // Occlusion 1 - visib_fract of the 12 instances (correct ones marked *):
  // 0.32* 0.10 0.02 0.61* | 0.65* 0.31* 0.49 0.12 | 0.00 0.62* 0.28 0.31*.
  const int expected_correct[kNumOcclusionBins] = {0, 0, 0, 3, 0,
                                                   0, 3, 0, 0, 0};
  const int expected_total[kNumOcclusionBins] = {2, 2, 1, 3, 1, 0, 3, 0, 0, 0};
  for (int bin = 0; bin < kNumOcclusionBins; ++bin) {
    EXPECT_EQ(summary.by_occlusion[bin].num_correct, expected_correct[bin])
        << bin;
    EXPECT_EQ(summary.by_occlusion[bin].num_instances, expected_total[bin])
        << bin;
  }
  EXPECT_TRUE(std::isnan(summary.by_occlusion[5].PercentCorrect()));
}

// The whitespace-separated words after `label` on the table's line that
// starts with it.
std::vector<std::string> RowAfter(const std::string& table,
                                  const std::string& label) {
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(label + " ", 0) != 0) continue;
    std::istringstream words(line.substr(label.size()));
    std::vector<std::string> result;
    for (std::string word; words >> word;) result.push_back(word);
    return result;
  }
  return {};
}

TEST(EvaluationSummaryTest, TableNamesEveryObjectAndBin) {
  const std::string table = FormatSummaryTable(PerturbedSummary());
  using Row = std::vector<std::string>;
  EXPECT_EQ(RowAfter(table, "obj 1"), Row({"2", "3", "66.67"})) << table;
  EXPECT_EQ(RowAfter(table, "obj 6"), Row({"0", "3", "0.00"})) << table;
  EXPECT_EQ(RowAfter(table, "obj 10"), Row({"2", "3", "66.67"})) << table;
  EXPECT_EQ(RowAfter(table, "mean over objects"), Row({"50.00"})) << table;
  EXPECT_EQ(RowAfter(table, "all instances"), Row({"6", "12", "50.00"}))
      << table;
  EXPECT_EQ(RowAfter(table, "0-10%"), Row({"0", "2", "0.00"})) << table;
  EXPECT_EQ(RowAfter(table, "30-40%"), Row({"3", "3", "100.00"})) << table;
  EXPECT_EQ(RowAfter(table, "50-60%"), Row({"0", "0", "-"})) << table;
  EXPECT_EQ(RowAfter(table, "90-100%"), Row({"0", "0", "-"})) << table;
  EXPECT_NE(table.find("missing estimates (counted wrong): 3"),
            std::string::npos);
}

TEST(EvaluationSummaryTest, JsonHoldsTheSameNumbers) {
  const std::string path = ::testing::TempDir() + "/eval_json/summary.json";
  WriteSummaryJson(path, PerturbedSummary());
  const nlohmann::json json = nlohmann::json::parse(std::ifstream(path));
  EXPECT_DOUBLE_EQ(json.at("correct_fraction_of_diameter").get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(json.at("mean_over_objects_percent_correct").get<double>(),
                   50.0);
  EXPECT_EQ(json.at("all_instances").at("num_correct").get<int>(), 6);
  ASSERT_EQ(json.at("objects").size(), 4u);
  EXPECT_EQ(json.at("objects")[3].at("obj_id").get<int>(), 10);
  EXPECT_EQ(json.at("objects")[3].at("num_correct").get<int>(), 2);
  ASSERT_EQ(json.at("occlusion_bins").size(), 10u);
  EXPECT_DOUBLE_EQ(
      json.at("occlusion_bins")[3].at("occlusion_min").get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(
      json.at("occlusion_bins")[3].at("percent_correct").get<double>(), 100.0);
  EXPECT_TRUE(json.at("occlusion_bins")[5].at("percent_correct").is_null());
  EXPECT_EQ(json.at("num_missing_estimates").get<int>(), 3);
  EXPECT_THROW(WriteSummaryJson("/proc/no/such/summary.json", {}), Error);
}

}  // namespace
}  // namespace posesynth

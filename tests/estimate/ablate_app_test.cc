// End-to-end: the posesynth_ablate program on the tiny dataset and forest of
// tiny_estimation_testing.h. Every refinement scheme runs, and the failure
// analysis of Krull et al. 2015, Sec. 5 adds up: wrong = optimiser failures +
// energy failures.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "posesynth/estimate/refinement_scheme_factory.h"
#include "tiny_estimation_testing.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_ablate";
constexpr int kObjId = testing::kTinyEstimationObjId;  // LM-O can

using testing::ReadText;

int RunApp(const std::string& arguments, const std::string& log) {
  return testing::RunProgram(kApp, arguments, log);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  return fields;
}

// One row of <output>_instances.csv.
struct InstanceRow {
  std::string scheme;
  int obj_id = 0;
  bool correct = false;
  double estimate_energy = 0.0;
  double truth_energy = 0.0;
};

std::vector<InstanceRow> ReadInstances(const std::string& path) {
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  std::map<std::string, size_t> column;
  for (size_t c = 0; c < header.size(); ++c) column[header[c]] = c;
  std::vector<InstanceRow> rows;
  while (std::getline(file, line)) {
    const std::vector<std::string> fields = SplitCsvLine(line);
    if (fields.size() != header.size()) {
      ADD_FAILURE() << path << ": line '" << line << "' has " << fields.size()
                    << " fields, the header " << header.size();
      continue;
    }
    InstanceRow row;
    row.scheme = fields[column.at("scheme")];
    row.obj_id = std::stoi(fields[column.at("obj_id")]);
    row.correct = fields[column.at("correct")] == "1";
    row.estimate_energy = std::stod(fields[column.at("estimate_energy")]);
    row.truth_energy = std::stod(fields[column.at("truth_energy")]);
    rows.push_back(row);
  }
  return rows;
}

class AblateAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The tiny data are shared and only read; outputs go to dir_.
    *data_ = testing::TinyEstimationData();
    *num_instances_ = testing::CountTestInstances(*data_ + "/dataset", kObjId);
    *dir_ = testing::ProcessTestDir("ablate_app_test");
    fs::create_directories(*dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  static std::string Flags() {
    return "--dataset=" + *data_ + "/dataset --forest=" + *data_ +
           "/forest.bin --energy=brachmann --num_hypotheses=64"
           " --threads=2 --seed=7 --ceres_max_iterations=3"
           " --ceres_max_energy_evaluations=40 --ceres_num_starts=2"
           " --anneal_num_chains=2 --anneal_steps=10";
  }

  static inline std::string* data_ = new std::string();
  static inline std::string* dir_ = new std::string();
  static inline int* num_instances_ = new int(0);
};

TEST_F(AblateAppTest, RunsEverySchemeAndItsFailureCountsAddUp) {
  ASSERT_EQ(*num_instances_, 2);  // 1 scene x 2 images, the object once each
  const std::string output = *dir_ + "/ablation";
  const std::string log = *dir_ + "/log.txt";
  ASSERT_EQ(RunApp(Flags() + " --ablate_output=" + output, log), 0)
      << ReadText(log);

  const std::vector<std::string> schemes = RefinementSchemeNames();
  ASSERT_EQ(schemes.size(), 5u);
  const std::string printed = ReadText(log);
  for (const std::string& scheme : schemes)
    EXPECT_NE(printed.find(scheme), std::string::npos) << printed;

  // The raw records: one per (scheme, instance).
  const std::vector<InstanceRow> instances =
      ReadInstances(output + "_instances.csv");
  ASSERT_EQ(instances.size(), schemes.size() * *num_instances_);
  std::map<std::string, int> rows_of, wrong_of, optimiser_failures_of;
  for (const InstanceRow& row : instances) {
    EXPECT_EQ(row.obj_id, kObjId);
    ++rows_of[row.scheme];
    if (!row.correct) {
      ++wrong_of[row.scheme];
      if (row.truth_energy < row.estimate_energy)
        ++optimiser_failures_of[row.scheme];
    }
  }

  // The records come instance by instance, in the order of the schemes. On
  // the same hypotheses no scheme ends above the best hypothesis, which is
  // the estimate of "none" (refinement_scheme.h).
  ASSERT_EQ(schemes.front(), "none");
  for (size_t i = 0; i < instances.size(); i += schemes.size()) {
    const double best_hypothesis_energy = instances[i].estimate_energy;
    for (size_t s = 0; s < schemes.size(); ++s) {
      EXPECT_EQ(instances[i + s].scheme, schemes[s]) << "record " << i + s;
      EXPECT_LE(instances[i + s].estimate_energy, best_hypothesis_energy + 1e-8)
          << "record " << i + s;
    }
  }

  const nlohmann::json rows =
      nlohmann::json::parse(std::ifstream(output + ".json"));
  ASSERT_TRUE(rows.is_array());
  ASSERT_EQ(rows.size(), schemes.size());
  for (size_t s = 0; s < schemes.size(); ++s) {
    const std::string& scheme = schemes[s];
    SCOPED_TRACE(scheme);
    const nlohmann::json& row = rows[s];
    EXPECT_EQ(row.at("scheme").get<std::string>(), scheme);
    EXPECT_EQ(rows_of[scheme], *num_instances_);
    const int instances_count = row.at("instances").get<int>();
    const int wrong = row.at("wrong").get<int>();
    const int optimiser_failures = row.at("optimiser_failures").get<int>();
    const int energy_failures = row.at("energy_failures").get<int>();
    EXPECT_EQ(instances_count, *num_instances_);
    EXPECT_GE(wrong, 0);
    EXPECT_LE(wrong, instances_count);
    EXPECT_EQ(wrong, optimiser_failures + energy_failures);
    // correct + wrong = instances, with correct from the percentage.
    const double percent =
        row.at("percent_correct").at(std::to_string(kObjId)).get<double>();
    EXPECT_NEAR(percent * instances_count / 100.0 + wrong, instances_count,
                1e-6);
    EXPECT_NEAR(row.at("mean_percent_correct").get<double>(), percent, 1e-6);
    // The summary agrees with the records.
    EXPECT_EQ(wrong, wrong_of[scheme]);
    EXPECT_EQ(optimiser_failures, optimiser_failures_of[scheme]);
    EXPECT_GT(row.at("mean_energy_evaluations").get<double>(), 0.0);
  }

  // The CSV holds the same rows, in the same order.
  std::ifstream csv(output + ".csv");
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  ASSERT_FALSE(header.empty());
  EXPECT_EQ(header.front(), "scheme");
  EXPECT_EQ(header.back(), "energy_failures");
  for (const std::string& scheme : schemes) {
    ASSERT_TRUE(std::getline(csv, line)) << "no row for " << scheme;
    const std::vector<std::string> fields = SplitCsvLine(line);
    ASSERT_EQ(fields.size(), header.size()) << line;
    EXPECT_EQ(fields.front(), scheme);
    const int wrong = std::stoi(fields[fields.size() - 3]);
    EXPECT_EQ(wrong, std::stoi(fields[fields.size() - 2]) +
                         std::stoi(fields[fields.size() - 1]))
        << line;
  }
  EXPECT_FALSE(std::getline(csv, line)) << "extra row: " << line;
}

TEST_F(AblateAppTest, UnknownSchemeIsNamedAndExitsWithOne) {
  const std::string log = *dir_ + "/log_bad.txt";
  EXPECT_EQ(RunApp(Flags() + " --ablate_schemes=none,sideways", log), 1);
  EXPECT_NE(ReadText(log).find("sideways"), std::string::npos) << ReadText(log);
}

}  // namespace
}  // namespace posesynth

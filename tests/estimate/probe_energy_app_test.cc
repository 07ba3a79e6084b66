// End-to-end: the posesynth_probe_energy program on the tiny dataset and
// forest of tiny_estimation_testing.h, with the truth's own error (oracle) as
// the probed energy against Brachmann's: every output is written, one row per
// instance, path point and profile sample, and the truth ranks first under
// its own error.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "tiny_estimation_testing.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_probe_energy";
constexpr int kObjId = testing::kTinyEstimationObjId;

using testing::ReadText;

std::vector<std::map<std::string, std::string>> ReadCsv(
    const std::string& path) {
  std::ifstream file(path);
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  if (!std::getline(file, line)) return rows;
  std::vector<std::string> header;
  std::stringstream names(line);
  for (std::string name; std::getline(names, name, ',');)
    header.push_back(name);
  while (std::getline(file, line)) {
    std::stringstream fields(line);
    std::map<std::string, std::string> row;
    size_t c = 0;
    for (std::string field; std::getline(fields, field, ','); ++c) {
      if (c < header.size()) row[header[c]] = field;
    }
    EXPECT_EQ(c, header.size()) << path << ": " << line;
    rows.push_back(row);
  }
  return rows;
}

class ProbeEnergyAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    *data_ = testing::TinyEstimationData();
    *dir_ = testing::ProcessTestDir("probe_energy_app_test");
    fs::create_directories(*dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  static std::string Flags() {
    return "--dataset=" + *data_ + "/dataset --forest=" + *data_ +
           "/forest.bin --energy=oracle --probe_reference_energy=brachmann"
           " --num_hypotheses=32 --inlier_num_refined=4 --threads=2"
           " --seed=7 --probe_path_points=5 --probe_profile_px=3"
           " --probe_depth_shift_px=2";
  }

  static inline std::string* data_ = new std::string();
  static inline std::string* dir_ = new std::string();
};

TEST_F(ProbeEnergyAppTest, WritesEveryOutputAndRanksTheTruthFirstByItsError) {
  const int instances =
      testing::CountTestInstances(*data_ + "/dataset", kObjId);
  ASSERT_EQ(instances, 2);
  const std::string output = *dir_ + "/probe";
  const std::string log = *dir_ + "/log.txt";
  ASSERT_EQ(
      testing::RunProgram(kApp, Flags() + " --probe_output=" + output, log), 0)
      << ReadText(log);
  EXPECT_NE(ReadText(log).find("a = oracle, b = brachmann"), std::string::npos)
      << ReadText(log);
  EXPECT_NE(ReadText(output + ".txt").find("around the truth, 2 instances"),
            std::string::npos);
  EXPECT_NE(ReadText(output + ".txt").find("depth at the truth, 2 instances"),
            std::string::npos);

  const auto rows = ReadCsv(output + "_instances.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& row : rows) {
    EXPECT_EQ(std::stoi(row.at("obj_id")), kObjId);
    EXPECT_EQ(std::stod(row.at("truth_energy_a")), 0.0);
    EXPECT_EQ(std::stoi(row.at("a_truth_rank_candidates")), 0);
    EXPECT_EQ(std::stoi(row.at("a_num_hypotheses")), 32);
    EXPECT_EQ(std::stoi(row.at("a_num_candidates")), 4 + 1);
    // The oracle's estimate is correct exactly when its error is < 0.1.
    EXPECT_EQ(row.at("a_correct") == "1",
              std::stod(row.at("a_estimate_energy_a")) < 0.1);
  }
  // Two searches per instance, five poses each.
  const auto paths = ReadCsv(output + "_paths.csv");
  EXPECT_EQ(paths.size(), 2u * 2 * 5);
  for (const auto& point : paths) {
    if (point.at("t") == "0") {
      EXPECT_EQ(std::stod(point.at("energy_a")), 0.0);
      EXPECT_EQ(std::stod(point.at("error_diameters")), 0.0);
    }
  }
  // Six axes of 7 offsets per instance.
  EXPECT_EQ(ReadCsv(output + "_profiles.csv").size(), 2u * 6 * 7);
  // Depth shifts of -2..2 depth pixels; the truth's own error ignores them.
  const auto shifts = ReadCsv(output + "_depth_shifts.csv");
  EXPECT_EQ(shifts.size(), 2u * 5);
  for (const auto& shift : shifts)
    EXPECT_EQ(std::stod(shift.at("energy_a")), 0.0);
  for (const char* png : {"_profiles.png", "_paths.png"}) {
    EXPECT_GT(fs::file_size(output + png), 1000u) << png;
  }
}

TEST_F(ProbeEnergyAppTest, BadFlagsAreNamedAndExitWithOne) {
  const std::string log = *dir_ + "/log_bad.txt";
  EXPECT_EQ(testing::RunProgram(kApp, Flags() + " --probe_path_points=1", log),
            1);
  EXPECT_NE(ReadText(log).find("--probe_path_points"), std::string::npos)
      << ReadText(log);
  EXPECT_EQ(
      testing::RunProgram(kApp, Flags() + " --search_energy=brachmann", log),
      1);
  EXPECT_NE(ReadText(log).find("--search_energy"), std::string::npos)
      << ReadText(log);
  EXPECT_EQ(
      testing::RunProgram(kApp, Flags() + " --probe_depth_shift_px=-1", log),
      1);
  EXPECT_NE(ReadText(log).find("--probe_depth_shift_px"), std::string::npos)
      << ReadText(log);
  // The truth's own error has no input channels.
  EXPECT_EQ(testing::RunProgram(kApp, Flags() + " --probe_channel_swaps", log),
            1);
  EXPECT_NE(ReadText(log).find("--probe_channel_swaps"), std::string::npos)
      << ReadText(log);
  EXPECT_EQ(testing::RunProgram(
                kApp, Flags() + " --probe_estimate_channel_swaps", log),
            1);
  EXPECT_NE(ReadText(log).find("--probe_estimate_channel_swaps needs a CNN"),
            std::string::npos)
      << ReadText(log);
}

}  // namespace
}  // namespace posesynth

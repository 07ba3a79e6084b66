// End-to-end: posesynth_tune_energy on the tiny dataset and forest of
// tiny_estimation_testing.h. It scores every setting of its grid and the
// flags' own settings on the same hypotheses; the grid holds the flags'
// settings, so its best scores at least as well as they do.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "../app_testing.h"
#include "tiny_estimation_testing.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_tune_energy";

TEST(TuneEnergyRunTest, TheGridsBestScoresAtLeastTheFlagsOwnSettings) {
  const std::string data = testing::TinyEstimationData();
  const std::string dir = testing::ProcessTestDir("tune_energy_run_test");
  fs::create_directories(dir);
  const std::string log = dir + "/log.txt";
  ASSERT_EQ(testing::RunProgram(kApp,
                                "--dataset=" + data +
                                    "/dataset --split=test --forest=" + data +
                                    "/forest.bin --num_hypotheses=64 --seed=7"
                                    " --brachmann_coordinate_weight=2"
                                    " --brachmann_depth_threshold_mm=20",
                                log),
            0)
      << testing::ReadText(log);
  const std::string printed = testing::ReadText(log);
  // 1 table x 2 images of one object; 6 x 6 weights, 4 x 4 thresholds, 3
  // probability floors.
  EXPECT_NE(printed.find("2 validation instances, 1728 settings"),
            std::string::npos)
      << printed;
  std::smatch flags;
  ASSERT_TRUE(std::regex_search(
      printed, flags,
      std::regex("the flags' own settings \\(lambda 1 / 2 / 1, tau 20 / 50 "
                 "mm, p_min 0.01\\): ([0-9.]+)%")))
      << printed;
  std::smatch best;
  ASSERT_TRUE(
      std::regex_search(printed, best, std::regex("p_min\\n +([0-9.]+) ")))
      << printed;
  EXPECT_GE(std::stod(best[1]), std::stod(flags[1])) << printed;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace posesynth

// End-to-end: the posesynth_tune_residual program on the tiny dataset and
// forest of the train_cnn_app test data with a tiny random network. It
// prints the table, writes its CSV with one row per candidate alpha, and
// writes the network with the alpha of the CSV's best row (the first of
// equals) and f's parameters unchanged; a bad candidate list or a missing
// weights file ends it with exit code 1, a message naming the problem, and
// no output.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../app_testing.h"
#include "../shared_test_data.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/cnn/weights_file.h"
#include "posesynth/core/rng.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

const std::string kApp = POSESYNTH_BINARY_DIR "/posesynth_tune_residual";

using testing::ReadText;

class TuneResidualAppTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    *data_ = testing::SharedTestData("train_cnn_app");
    *dir_ = testing::ProcessTestDir("tune_residual_app_test");
    fs::create_directories(*dir_);
    CnnArchitecture architecture;
    architecture.input_size_px = 24;
    architecture.conv1 = architecture.conv2 = architecture.conv3 = 3;
    architecture.conv4 = architecture.fc1 = architecture.fc2 = 4;
    Rng rng(5);
    EnergyNetwork(architecture, rng).Save(*dir_ + "/f.pscnn");
  }
  static void TearDownTestSuite() { fs::remove_all(*dir_); }

  static std::string Flags(const std::string& weights,
                           const std::string& output) {
    return "--dataset=" + *data_ + "/dataset --split=test --forest=" + *data_ +
           "/forest.bin --max_frames=4 --num_hypotheses=16"
           " --inlier_num_refined=2 --inlier_max_steps=5"
           " --energy_max_triangles=2000 --threads=1 --seed=3 --cnn_weights=" +
           *dir_ + "/f.pscnn --residual_brachmann_weights=" + weights +
           " --output_weights=" + output;
  }

  static inline std::string* data_ = new std::string();
  static inline std::string* dir_ = new std::string();
};

TEST_F(TuneResidualAppTest, WritesTheNetworkWithTheBestRowsAlpha) {
  const std::string output = *dir_ + "/residual.pscnn";
  const std::string log = *dir_ + "/log.txt";
  ASSERT_EQ(testing::RunProgram(kApp, Flags("0,1e9", output), log), 0)
      << ReadText(log);
  EXPECT_NE(ReadText(log).find("<- best"), std::string::npos) << ReadText(log);

  // The CSV: a row per alpha, in order; the best is the first highest.
  std::stringstream csv(ReadText(output + ".csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "brachmann_weight,correct,instances,accuracy_percent");
  std::vector<double> alphas, percents;
  while (std::getline(csv, line)) {
    std::stringstream row(line);
    std::string alpha, correct, instances, percent;
    std::getline(row, alpha, ',');
    std::getline(row, correct, ',');
    std::getline(row, instances, ',');
    std::getline(row, percent, ',');
    EXPECT_GT(std::stoi(instances), 0) << line;
    alphas.push_back(std::stod(alpha));
    percents.push_back(std::stod(percent));
  }
  ASSERT_EQ(alphas, (std::vector<double>{0.0, 1e9}));
  const double best_alpha = percents[1] > percents[0] ? 1e9 : 0.0;

  const WeightsBlock tuned = ReadWeightsFile(output);
  const WeightsBlock f = ReadWeightsFile(*dir_ + "/f.pscnn");
  EXPECT_EQ(tuned.header.brachmann_weight, best_alpha);
  EXPECT_EQ(tuned.parameters, f.parameters);
  EXPECT_NE(tuned.header.training_config.find("posesynth_tune_residual"),
            std::string::npos);
}

TEST_F(TuneResidualAppTest, BadInputsAreNamedAndExitWithOne) {
  struct Case {
    std::string flags, expected;
  };
  const std::string output = *dir_ + "/bad.pscnn";
  const std::vector<Case> cases = {
      {Flags("1,-3", output), "'-3' is not a finite number >= 0"},
      {Flags("1,x", output), "'x' is not a finite number >= 0"},
      {Flags("", output), "--residual_brachmann_weights is empty"},
      {Flags("1", output) + " --cnn_weights=/nonexistent/f.pscnn",
       "/nonexistent/f.pscnn"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.flags);
    const std::string log = *dir_ + "/bad_log.txt";
    EXPECT_EQ(testing::RunProgram(kApp, c.flags, log), 1);
    EXPECT_NE(ReadText(log).find(c.expected), std::string::npos)
        << ReadText(log);
    EXPECT_FALSE(fs::exists(output));
  }
}

}  // namespace
}  // namespace posesynth

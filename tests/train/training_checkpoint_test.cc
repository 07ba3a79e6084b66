#include "posesynth/train/training_checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

TrainingState ExampleState() {
  TrainingState state;
  state.header.architecture.input_size_px = 16;
  state.header.architecture.conv1 = 2;
  state.header.architecture.conv2 = 2;
  state.header.architecture.conv3 = 2;
  state.header.architecture.conv4 = 3;
  state.header.architecture.fc1 = 2;
  state.header.architecture.fc2 = 2;
  state.header.training_config = "--seed=5";
  state.header.seed = 5;
  const int64_t n = state.header.architecture.NumParameters();
  for (int64_t i = 0; i < n; ++i) {
    state.parameters.push_back(0.001f * i);
    state.best_parameters.push_back(-0.002f * i);
  }
  state.step = 2;
  state.best_accuracy = 37.5;
  state.best_step = 2;
  state.rng_state = "1 2 3 4";
  state.log = {{0, 1.5, 2.5, 0.3, 0.1, -1.0, 4.0},
               {1, 1.25, 2.75, 0.35, 0.1, 37.5, 9.0}};
  return state;
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
}

TEST(TrainingCheckpointTest, RoundTripKeepsEveryField) {
  const std::string path = TempPath("state.ckpt");
  const TrainingState state = ExampleState();
  WriteCheckpoint(path, state);
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
  const TrainingState read = ReadCheckpoint(path);
  EXPECT_EQ(read.step, 2);
  EXPECT_EQ(read.header.architecture, state.header.architecture);
  EXPECT_EQ(read.header.training_config, "--seed=5");
  EXPECT_EQ(read.parameters, state.parameters);
  EXPECT_EQ(read.best_parameters, state.best_parameters);
  EXPECT_EQ(read.best_accuracy, 37.5);
  EXPECT_EQ(read.best_step, 2);
  EXPECT_EQ(read.rng_state, "1 2 3 4");
  ASSERT_EQ(read.log.size(), 2u);
  EXPECT_EQ(read.log[1].mean_sample_energy, 2.75);
  EXPECT_EQ(read.log[1].validation_accuracy, 37.5);
  EXPECT_EQ(read.log[1].seconds, 9.0);
  std::remove(path.c_str());
}

TEST(TrainingCheckpointTest, RefusesTruncatedAndForeignFiles) {
  const std::string path = TempPath("good.ckpt");
  const std::string bad = TempPath("bad.ckpt");
  WriteCheckpoint(path, ExampleState());
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes(std::istreambuf_iterator<char>(in), {});
  for (size_t keep :
       {size_t{6}, size_t{30}, bytes.size() / 2, bytes.size() - 1}) {
    std::ofstream(bad, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), keep);
    EXPECT_THROW(ReadCheckpoint(bad), Error) << keep;
  }
  EXPECT_THROW(ReadCheckpoint(TempPath("missing.ckpt")), Error);
  std::remove(path.c_str());
  std::remove(bad.c_str());
}

}  // namespace
}  // namespace posesynth

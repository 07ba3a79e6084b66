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
  state.header.input_encoding.depth_clip_diameters = 1.0;
  const int64_t n = state.header.architecture.NumParameters();
  for (int64_t i = 0; i < n; ++i) {
    state.parameters.push_back(0.001f * i);
    state.best_parameters.push_back(-0.002f * i);
  }
  state.step = 2;
  state.best_accuracy = 37.5;
  state.best_step = 2;
  state.rng_state = "1 2 3 4";
  for (int step = 0; step < 2; ++step) {
    TrainingLogRow row;
    row.step = step;
    row.energy_ground_truth = 1.5 - 0.25 * step;
    row.mean_sample_energy = 2.5 + 0.25 * step;
    row.min_sample_energy = 0.75;
    row.acceptance_rate = 0.3;
    row.learning_rate = 0.1;
    row.validation_accuracy = step == 1 ? 37.5 : -1.0;
    row.validation_instances = step == 1 ? 64 : 0;
    row.seconds = 4.0 + 5.0 * step;
    row.search_truth_share = step == 1 ? 0.625 : -1.0;
    row.chain_start_rotation_deg = 12.5 * step;
    row.chain_start_translation_mm = 30.0 + step;
    row.chain_rotation_deg = 1.5;
    row.chain_translation_mm = step == 1 ? 4.0 : -1.0;
    row.saturated_share = {0.5, 0.25, 0, 0, 0, 0.125};
    row.gradient_norm = {1, 2, 3, 4, 5, 6, 7.5};
    row.step_norm = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
    state.log.push_back(row);
  }
  return state;
}

template <typename T>
void Put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

// What ExampleState's checkpoint holds before its log rows, as `version`
// writes it: magic, version, step 2, best accuracy 37.5 at step 2, the rng
// state "1 2 3 4", 2 rows.
void PutHeaderOfExampleState(std::ostream& out, uint32_t version) {
  out.write("PSTRAINC", 8);
  Put(out, version);
  Put(out, int32_t{2});
  Put(out, 37.5);
  Put(out, int32_t{2});
  Put(out, uint32_t{7});
  out.write("1 2 3 4", 7);
  Put(out, uint32_t{2});
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
}

TEST(TrainingCheckpointTest, RoundTripKeepsEveryField) {
  const std::string path = TempPath("state.ckpt");
  const TrainingState state = ExampleState();
  WriteCheckpoint(path, state);
  EXPECT_FALSE(std::ifstream(path + ".partial").good());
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
  EXPECT_EQ(read.log[1].min_sample_energy, 0.75);
  EXPECT_EQ(read.log[1].validation_instances, 64);
  EXPECT_EQ(read.log[0].search_truth_share, -1.0);
  EXPECT_EQ(read.log[1].search_truth_share, 0.625);
  EXPECT_EQ(read.log[1].chain_start_rotation_deg, 12.5);
  EXPECT_EQ(read.log[1].chain_start_translation_mm, 31.0);
  EXPECT_EQ(read.log[1].chain_rotation_deg, 1.5);
  EXPECT_EQ(read.log[1].chain_translation_mm, 4.0);
  EXPECT_EQ(read.log[0].chain_translation_mm, -1.0);
  EXPECT_EQ(read.log[1].saturated_share, state.log[1].saturated_share);
  EXPECT_EQ(read.log[1].gradient_norm, state.log[1].gradient_norm);
  EXPECT_EQ(read.log[1].step_norm, state.log[1].step_norm);
  EXPECT_EQ(read.header.input_encoding.depth_clip_diameters, 1.0);
  std::remove(path.c_str());
}

TEST(TrainingCheckpointTest, ReadsVersionOneRowsWithoutDiagnostics) {
  // A version-1 checkpoint: rows of int32 step + six doubles.
  const TrainingState state = ExampleState();
  const std::string path = TempPath("v1.ckpt");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    PutHeaderOfExampleState(out, 1);
    for (const TrainingLogRow& row : state.log) {
      Put(out, int32_t{row.step});
      for (double v : {row.energy_ground_truth, row.mean_sample_energy,
                       row.acceptance_rate, row.learning_rate,
                       row.validation_accuracy, row.seconds}) {
        Put(out, v);
      }
    }
    WriteWeights(out, {state.header, state.parameters});
    WriteWeights(out, {state.header, state.best_parameters});
    out.write("PSEND", 5);
  }
  const TrainingState read = ReadCheckpoint(path);
  ASSERT_EQ(read.log.size(), 2u);
  EXPECT_EQ(read.log[1].energy_ground_truth, 1.25);
  EXPECT_EQ(read.log[1].acceptance_rate, 0.3);
  EXPECT_EQ(read.log[1].validation_accuracy, 37.5);
  EXPECT_EQ(read.log[1].seconds, 9.0);
  EXPECT_TRUE(read.log[1].gradient_norm.empty());
  EXPECT_EQ(read.parameters, state.parameters);
  std::remove(path.c_str());
}

// ExampleState written as checkpoint `version` 2, 3 or 4: the rows of
// version 4, for version 3 without the chain's distances, for version 2 also
// without the search's truth share; no average.
void WriteExampleStateAsVersion(const std::string& path, uint32_t version) {
  const TrainingState state = ExampleState();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  PutHeaderOfExampleState(out, version);
  for (const TrainingLogRow& row : state.log) {
    Put(out, int32_t{row.step});
    for (double v : {row.energy_ground_truth, row.mean_sample_energy,
                     row.min_sample_energy, row.acceptance_rate,
                     row.learning_rate, row.validation_accuracy, row.seconds}) {
      Put(out, v);
    }
    Put(out, int32_t{row.validation_instances});
    if (version >= 3) Put(out, row.search_truth_share);
    if (version >= 4) {
      for (double v :
           {row.chain_start_rotation_deg, row.chain_start_translation_mm,
            row.chain_rotation_deg, row.chain_translation_mm}) {
        Put(out, v);
      }
    }
    for (const std::vector<double>* values :
         {&row.saturated_share, &row.gradient_norm, &row.step_norm}) {
      Put(out, static_cast<uint32_t>(values->size()));
      for (double v : *values) Put(out, v);
    }
  }
  WriteWeights(out, {state.header, state.parameters});
  WriteWeights(out, {state.header, state.best_parameters});
  out.write("PSEND", 5);
}

TEST(TrainingCheckpointTest, ReadsVersionTwoRowsWithoutSearchShare) {
  // search_truth_share reads as -1 (no search negatives).
  const TrainingState state = ExampleState();
  const std::string path = TempPath("v2.ckpt");
  WriteExampleStateAsVersion(path, 2);
  const TrainingState read = ReadCheckpoint(path);
  ASSERT_EQ(read.log.size(), 2u);
  EXPECT_EQ(read.log[1].validation_instances, 64);
  EXPECT_EQ(read.log[1].search_truth_share, -1.0);
  EXPECT_EQ(read.log[1].step_norm, state.log[1].step_norm);
  EXPECT_EQ(read.parameters, state.parameters);
  std::remove(path.c_str());
}

TEST(TrainingCheckpointTest, ReadsVersionThreeRowsWithoutChainDistances) {
  // The chain's distances from the truth read as -1 (not logged).
  const TrainingState state = ExampleState();
  const std::string path = TempPath("v3.ckpt");
  WriteExampleStateAsVersion(path, 3);
  const TrainingState read = ReadCheckpoint(path);
  ASSERT_EQ(read.log.size(), 2u);
  EXPECT_EQ(read.log[1].search_truth_share, 0.625);
  for (const TrainingLogRow& row : read.log) {
    EXPECT_EQ(row.chain_start_rotation_deg, -1.0);
    EXPECT_EQ(row.chain_start_translation_mm, -1.0);
    EXPECT_EQ(row.chain_rotation_deg, -1.0);
    EXPECT_EQ(row.chain_translation_mm, -1.0);
  }
  EXPECT_EQ(read.log[1].step_norm, state.log[1].step_norm);
  std::remove(path.c_str());
}

TEST(TrainingCheckpointTest, ReadsVersionFourWithoutAnAverage) {
  const TrainingState state = ExampleState();
  const std::string path = TempPath("v4.ckpt");
  WriteExampleStateAsVersion(path, 4);
  const TrainingState read = ReadCheckpoint(path);
  EXPECT_EQ(read.log[1].chain_start_translation_mm, 31.0);
  EXPECT_EQ(read.num_averaged, 0);
  EXPECT_TRUE(read.averaged_parameters.empty());
  EXPECT_EQ(read.best_parameters, state.best_parameters);
  std::remove(path.c_str());
}

// An averaged state: the mean of its last two steps' weights beside the
// current and the best ones.
TrainingState AveragedExampleState() {
  TrainingState state = ExampleState();
  for (size_t i = 0; i < state.parameters.size(); ++i) {
    state.averaged_parameters.push_back(0.003f * i + 0.5f);
  }
  state.num_averaged = 2;
  return state;
}

TEST(TrainingCheckpointTest, RoundTripKeepsTheAverage) {
  const std::string path = TempPath("averaged.ckpt");
  const TrainingState state = AveragedExampleState();
  WriteCheckpoint(path, state);
  const TrainingState read = ReadCheckpoint(path);
  EXPECT_EQ(read.num_averaged, 2);
  EXPECT_EQ(read.averaged_parameters, state.averaged_parameters);
  EXPECT_EQ(read.parameters, state.parameters);
  EXPECT_EQ(read.best_parameters, state.best_parameters);
  std::remove(path.c_str());
}

TEST(TrainingCheckpointTest, AnAverageOfMoreStepsThanDoneIsRefused) {
  const std::string path = TempPath("forged_average.ckpt");
  TrainingState state = AveragedExampleState();
  state.num_averaged = 3;  // the state is at step 2
  WriteCheckpoint(path, state);
  try {
    ReadCheckpoint(path);
    ADD_FAILURE() << "an average of 3 steps at step 2 was read";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("average of 3 steps"),
              std::string::npos)
        << error.what();
  }
  std::remove(path.c_str());
}

TEST(TrainingCheckpointTest, ARunYieldsTheAverageThenTheBestThenTheCurrent) {
  TrainingState state = AveragedExampleState();
  EXPECT_EQ(ResultParameters(state), state.averaged_parameters);
  state.num_averaged = 0;
  state.averaged_parameters.clear();
  EXPECT_EQ(ResultParameters(state), state.best_parameters);
  state.best_step = -1;  // never validated
  EXPECT_EQ(ResultParameters(state), state.parameters);
}

TEST(TrainingCheckpointTest, RefusesTruncatedAndForeignFiles) {
  const std::string path = TempPath("good.ckpt");
  const std::string bad = TempPath("bad.ckpt");
  WriteCheckpoint(path, AveragedExampleState());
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

// A header that promises 2^24 log rows in a file of 40 bytes is refused as
// truncated, after reading what is there (it used to allocate the 2^24 rows,
// 2.4 GB, first).
TEST(TrainingCheckpointTest, RefusesALogLongerThanTheFile) {
  const std::string path = TempPath("forged_rows.ckpt");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write("PSTRAINC", 8);
    Put(out, uint32_t{2});
    Put(out, int32_t{1 << 24});   // step
    Put(out, -1.0);               // best accuracy
    Put(out, int32_t{-1});        // best step
    Put(out, uint32_t{0});        // rng state length
    Put(out, uint32_t{1 << 24});  // log rows
  }
  try {
    ReadCheckpoint(path);
    ADD_FAILURE() << "a forged checkpoint was read";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("truncated"), std::string::npos)
        << error.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace posesynth

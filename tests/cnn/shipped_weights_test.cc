// The CNN weights shipped in models/ (models/README.md) are what the README
// says they are: the demo's network (16/16/16/32 kernels, 32/32 neurons,
// 40x40 input, depth in diameters clipped to +-1), f alone with the mean
// pool for the demo, and E = 10 E_B + f at 640x480 with either pool (the
// two experts whose mean posesynth_estimate takes), f alone at 640x480 with
// either pool, the weights averaged over 2000 steps from the same start,
// those two and a second draw of each with 10 E_B, and f alone at 640x480
// on supersampled input; each trained file beside its initial weights, the
// chance baseline, of the same network and seed.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "posesynth/cnn/weights_file.h"

namespace posesynth {
namespace {

const std::string kModels = POSESYNTH_SOURCE_DIR "/models/";

CnnArchitecture DemoArchitecture(GlobalPool global_pool) {
  CnnArchitecture architecture;
  architecture.input_size_px = 40;
  architecture.conv1 = 16;
  architecture.conv2 = 16;
  architecture.conv3 = 16;
  architecture.conv4 = 32;
  architecture.fc1 = 32;
  architecture.fc2 = 32;
  architecture.global_pool = global_pool;
  return architecture;
}

void ExpectTrainedBesideInitial(const std::string& name, GlobalPool global_pool,
                                double brachmann_weight,
                                int supersampling = 1) {
  SCOPED_TRACE(name);
  const WeightsBlock trained = ReadWeightsFile(kModels + name + ".pscnn");
  const WeightsBlock initial =
      ReadWeightsFile(kModels + name + "_initial.pscnn");
  for (const WeightsBlock* block : {&trained, &initial}) {
    EXPECT_EQ(block->header.architecture, DemoArchitecture(global_pool));
    EXPECT_EQ(block->header.input_encoding.depth_clip_diameters, 1.0);
    EXPECT_EQ(block->header.brachmann_weight, brachmann_weight);
    EXPECT_EQ(block->header.input_encoding.supersampling, supersampling);
  }
  EXPECT_EQ(trained.header.seed, initial.header.seed);
  EXPECT_NE(trained.parameters, initial.parameters);
}

TEST(ShippedWeights, TheDemosNetworkIsTheLearnedEnergyAlone) {
  ExpectTrainedBesideInitial("cnn_demo_lmo", GlobalPool::kMean, 0.0);
}

TEST(ShippedWeights, The640NetworksWeighBrachmannsEnergyByTen) {
  ExpectTrainedBesideInitial("cnn_lmo_640", GlobalPool::kMean, 10.0);
  ExpectTrainedBesideInitial("cnn_lmo_640_max", GlobalPool::kMax, 10.0);
}

TEST(ShippedWeights, TheAveragedNetworksAreFAloneFromTheEnsemblesStart) {
  const struct {
    const char* name;
    const char* start;
    GlobalPool global_pool;
  } networks[] = {
      {"cnn_lmo_640_avg_f", "cnn_lmo_640_initial", GlobalPool::kMean},
      {"cnn_lmo_640_avg_max_f", "cnn_lmo_640_max_initial", GlobalPool::kMax}};
  for (const auto& network : networks) {
    SCOPED_TRACE(network.name);
    const WeightsBlock trained =
        ReadWeightsFile(kModels + network.name + ".pscnn");
    const WeightsBlock initial =
        ReadWeightsFile(kModels + network.start + ".pscnn");
    EXPECT_EQ(trained.header.architecture,
              DemoArchitecture(network.global_pool));
    EXPECT_EQ(trained.header.brachmann_weight, 0.0);
    EXPECT_EQ(trained.header.input_encoding.depth_clip_diameters, 1.0);
    EXPECT_EQ(trained.header.input_encoding.supersampling, 1);
    EXPECT_EQ(trained.header.seed, initial.header.seed);
    // The training that made them averaged its weights over 2000 steps.
    for (const char* flag :
         {"--cnn_average_from_step=200\n", "--cnn_steps=2000\n"}) {
      EXPECT_NE(trained.header.training_config.find(flag), std::string::npos)
          << flag;
    }
    ASSERT_EQ(trained.parameters.size(), initial.parameters.size());
    EXPECT_NE(trained.parameters, initial.parameters);
  }
}

TEST(ShippedWeights, TheFourAveragedNetworksWeighBrachmannsEnergyByTen) {
  const struct {
    const char* name;
    GlobalPool global_pool;
    uint64_t seed;
  } networks[] = {{"cnn_lmo_640_avg", GlobalPool::kMean, 1},
                  {"cnn_lmo_640_avg_max", GlobalPool::kMax, 1},
                  {"cnn_lmo_640_avg_seed2", GlobalPool::kMean, 2},
                  {"cnn_lmo_640_avg_max_seed2", GlobalPool::kMax, 2}};
  std::vector<std::vector<float>> parameters;
  for (const auto& network : networks) {
    SCOPED_TRACE(network.name);
    const WeightsBlock block =
        ReadWeightsFile(kModels + network.name + ".pscnn");
    EXPECT_EQ(block.header.architecture, DemoArchitecture(network.global_pool));
    EXPECT_EQ(block.header.brachmann_weight, 10.0);
    EXPECT_EQ(block.header.input_encoding.supersampling, 1);
    EXPECT_EQ(block.header.seed, network.seed);
    EXPECT_NE(
        block.header.training_config.find("--cnn_average_from_step=200\n"),
        std::string::npos);
    parameters.push_back(block.parameters);
  }
  // The seed-1 pair is the f-alone pair with alpha 10; the seed-2 pair is
  // another draw.
  EXPECT_EQ(parameters[0],
            ReadWeightsFile(kModels + "cnn_lmo_640_avg_f.pscnn").parameters);
  EXPECT_EQ(
      parameters[1],
      ReadWeightsFile(kModels + "cnn_lmo_640_avg_max_f.pscnn").parameters);
  EXPECT_NE(parameters[0], parameters[2]);
  EXPECT_NE(parameters[1], parameters[3]);
}

TEST(ShippedWeights, The640SupersampledNetworkIsTheLearnedEnergyAlone) {
  ExpectTrainedBesideInitial("cnn_lmo_640_ss3", GlobalPool::kMean, 0.0, 3);
}

}  // namespace
}  // namespace posesynth

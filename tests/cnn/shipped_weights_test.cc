// The CNN weights shipped in models/ (models/README.md) are what the README
// says they are: the demo's network (16/16/16/32 kernels, 32/32 neurons,
// 40x40 input, depth in diameters clipped to +-1), f alone with the mean
// pool for the demo, and E = 10 E_B + f at 640x480 with either pool (the
// two experts whose mean posesynth_estimate takes) and the same two
// networks as f alone, and f alone at 640x480 on supersampled input; each
// trained file beside its initial weights, the chance baseline, of the same
// network and seed.
#include <gtest/gtest.h>

#include <string>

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

TEST(ShippedWeights, The640NetworksWithoutBrachmannsEnergyAreTheSameNetworks) {
  for (const char* name : {"cnn_lmo_640", "cnn_lmo_640_max"}) {
    SCOPED_TRACE(name);
    const WeightsBlock with = ReadWeightsFile(kModels + name + ".pscnn");
    const WeightsBlock without = ReadWeightsFile(kModels + name + "_f.pscnn");
    EXPECT_EQ(without.header.brachmann_weight, 0.0);
    EXPECT_EQ(without.header.architecture, with.header.architecture);
    EXPECT_EQ(without.header.input_encoding.depth_clip_diameters,
              with.header.input_encoding.depth_clip_diameters);
    EXPECT_EQ(without.header.input_encoding.supersampling,
              with.header.input_encoding.supersampling);
    EXPECT_EQ(without.header.seed, with.header.seed);
    EXPECT_EQ(without.parameters, with.parameters);
  }
}

TEST(ShippedWeights, The640SupersampledNetworkIsTheLearnedEnergyAlone) {
  ExpectTrainedBesideInitial("cnn_lmo_640_ss3", GlobalPool::kMean, 0.0, 3);
}

}  // namespace
}  // namespace posesynth

// MakeEnergy's "cnn": the loaded network computes in
// CnnEnergyConfig::forward_precision (float32 unless asked), and bfloat16
// is refused where this machine cannot run it (EnergyNetwork::
// BFloat16Supported). Several comma-separated weights files make one
// CnnEnergy of all the networks where they take one input, else a
// MeanEnergy; an empty name among them is refused. "consensus" is the
// ConsensusEnergy; a consensus weight w makes any other energy E + w C, and
// a negative or non-finite weight is refused.
#include "posesynth/energy/energy_factory.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "posesynth/core/error.h"
#include "posesynth/energy/mean_energy.h"
#include "synthetic_frame_testing.h"

namespace posesynth {
namespace {

CnnPrecision NetworkPrecision(const Energy& energy) {
  const auto* cnn = dynamic_cast<const CnnEnergy*>(&energy);
  EXPECT_NE(cnn, nullptr);
  return cnn ? cnn->networks().front()->forward_precision()
             : CnnPrecision::kFloat32;
}

TEST(EnergyFactoryTest, CnnNetworkComputesInTheConfiguredPrecision) {
  EnergyFactoryConfig config;
  config.cnn.weights_path = POSESYNTH_SOURCE_DIR "/models/cnn_demo_lmo.pscnn";
  EXPECT_EQ(NetworkPrecision(*MakeEnergy("cnn", config)),
            CnnPrecision::kFloat32);

  config.cnn.forward_precision = CnnPrecision::kBFloat16;
  if (!EnergyNetwork::BFloat16Supported()) {
    EXPECT_THROW(MakeEnergy("cnn", config), Error);
    return;
  }
  EXPECT_EQ(NetworkPrecision(*MakeEnergy("cnn", config)),
            CnnPrecision::kBFloat16);
}

const std::string kDemoWeights =
    POSESYNTH_SOURCE_DIR "/models/cnn_demo_lmo.pscnn";

TEST(EnergyFactoryTest, WeightsFilesOfOneInputMakeOneCnnEnergy) {
  EnergyFactoryConfig config;
  config.cnn.weights_path = kDemoWeights + "," + kDemoWeights;
  const std::unique_ptr<Energy> energy = MakeEnergy("cnn", config);
  const auto* cnn = dynamic_cast<const CnnEnergy*>(energy.get());
  ASSERT_NE(cnn, nullptr);
  EXPECT_EQ(cnn->networks().size(), 2u);
  config.cnn.weights_path = kDemoWeights;
  const std::unique_ptr<Energy> one = MakeEnergy("cnn", config);
  ASSERT_NE(dynamic_cast<const CnnEnergy*>(one.get()), nullptr);
  EXPECT_EQ(dynamic_cast<const CnnEnergy*>(one.get())->networks().size(), 1u);
}

TEST(EnergyFactoryTest, WeightsFilesOfDifferentInputsMakeAMeanEnergy) {
  // A network of another input size than the demo's 40 px.
  CnnArchitecture architecture;
  architecture.input_size_px = 24;
  architecture.conv1 = architecture.conv2 = architecture.conv3 = 2;
  architecture.conv4 = architecture.fc1 = architecture.fc2 = 2;
  Rng rng(1);
  const std::string other = ::testing::TempDir() + "/other_input_" +
                            std::to_string(getpid()) + ".pscnn";
  EnergyNetwork(architecture, rng).Save(other);
  EnergyFactoryConfig config;
  config.cnn.weights_path = kDemoWeights + "," + other;
  const std::unique_ptr<Energy> energy = MakeEnergy("cnn", config);
  std::remove(other.c_str());
  const auto* mean = dynamic_cast<const MeanEnergy*>(energy.get());
  ASSERT_NE(mean, nullptr);
  EXPECT_EQ(mean->experts().size(), 2u);
}

TEST(EnergyFactoryTest, RefusesAnEmptyNameAmongTheWeightsFiles) {
  EnergyFactoryConfig config;
  for (const std::string& files : {kDemoWeights + ",", "," + kDemoWeights,
                                   kDemoWeights + ",," + kDemoWeights}) {
    config.cnn.weights_path = files;
    try {
      MakeEnergy("cnn", config);
      ADD_FAILURE() << files << " was accepted";
    } catch (const Error& error) {
      EXPECT_EQ(
          std::string(error.what()),
          "energy 'cnn': an empty name in the weights files '" + files + "'");
    }
  }
}

TEST(EnergyFactoryTest, ConsensusWeightAddsTheConsensusToTheEnergy) {
  testing::SyntheticFrameOptions options;
  options.outlier_fraction = 0.3;
  const testing::SyntheticFrame frame = testing::MakeSyntheticFrame(options);
  Rng rng(2);
  const Pose pose = testing::PerturbedPose(frame.truth, 3.0, 8.0, &rng);
  EnergyFactoryConfig config;
  const std::unique_ptr<Energy> consensus = MakeEnergy("consensus", config);
  ASSERT_NE(dynamic_cast<const ConsensusEnergy*>(consensus.get()), nullptr);
  const double c = consensus->Evaluate(frame.observation(), pose);
  const double e_b =
      MakeEnergy("brachmann", config)->Evaluate(frame.observation(), pose);
  EXPECT_GT(c, 0.0);

  config.consensus_weight = 2.5;
  EXPECT_NEAR(
      MakeEnergy("brachmann", config)->Evaluate(frame.observation(), pose),
      e_b + 2.5 * c, 1e-9);
  // The consensus itself is not added to itself.
  EXPECT_EQ(
      MakeEnergy("consensus", config)->Evaluate(frame.observation(), pose), c);
  for (double bad : {-1.0, std::nan("")}) {
    config.consensus_weight = bad;
    EXPECT_THROW(MakeEnergy("brachmann", config), Error) << bad;
  }
}

TEST(EnergyFactoryTest, NamesTheConsensusAmongTheKnownEnergies) {
  const std::vector<std::string> names = EnergyNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "consensus"), names.end());
  try {
    MakeEnergy("nonsense", EnergyFactoryConfig());
    ADD_FAILURE() << "an unknown energy was made";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("brachmann, cnn, consensus"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace posesynth

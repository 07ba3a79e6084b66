// MakeEnergy's "cnn": the loaded network computes in
// CnnEnergyConfig::forward_precision (float32 unless asked), and bfloat16
// is refused where this machine cannot run it (EnergyNetwork::
// BFloat16Supported).
#include "posesynth/energy/energy_factory.h"

#include <gtest/gtest.h>

#include <memory>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

CnnPrecision NetworkPrecision(const Energy& energy) {
  const auto* cnn = dynamic_cast<const CnnEnergy*>(&energy);
  EXPECT_NE(cnn, nullptr);
  return cnn ? cnn->shared_network()->forward_precision()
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

}  // namespace
}  // namespace posesynth

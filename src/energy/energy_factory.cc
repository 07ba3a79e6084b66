#include "posesynth/energy/energy_factory.h"

#include "posesynth/core/error.h"

namespace posesynth {

std::unique_ptr<Energy> MakeEnergy(const std::string& name,
                                   const EnergyFactoryConfig& config) {
  if (name == "brachmann") {
    return std::make_unique<BrachmannEnergy>(config.brachmann);
  }
  if (name == "cnn") {
    if (config.cnn.weights_path.empty()) {
      throw Error("energy 'cnn' needs a weights file (CnnEnergyConfig)");
    }
    auto network = std::make_shared<EnergyNetwork>(
        EnergyNetwork::Load(config.cnn.weights_path));
    network->SetForwardPrecision(config.cnn.forward_precision);
    return std::make_unique<CnnEnergy>(network, config.cnn);
  }
  std::string known;
  for (const std::string& energy : EnergyNames()) {
    known += (known.empty() ? "" : ", ") + energy;
  }
  throw Error("unknown energy '" + name + "' (known: " + known + ")");
}

std::vector<std::string> EnergyNames() { return {"brachmann", "cnn"}; }

}  // namespace posesynth

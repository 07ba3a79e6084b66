#include "posesynth/energy/energy_factory.h"

#include "posesynth/core/error.h"

namespace posesynth {

std::unique_ptr<Energy> MakeEnergy(const std::string& name,
                                   const EnergyFactoryConfig& config) {
  if (name == "brachmann") {
    return std::make_unique<BrachmannEnergy>(config.brachmann);
  }
  std::string known;
  for (const std::string& energy : EnergyNames()) {
    known += (known.empty() ? "" : ", ") + energy;
  }
  throw Error("unknown energy '" + name + "' (known: " + known + ")");
}

std::vector<std::string> EnergyNames() { return {"brachmann"}; }

}  // namespace posesynth

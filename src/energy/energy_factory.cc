#include "posesynth/energy/energy_factory.h"

#include <sstream>
#include <utility>

#include "posesynth/core/error.h"
#include "posesynth/energy/mean_energy.h"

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
    // Several files, comma-separated: the mean of their energies.
    const std::string& files = config.cnn.weights_path;
    if (files.front() == ',' || files.back() == ',' ||
        files.find(",,") != std::string::npos) {
      throw Error("energy 'cnn': an empty name in the weights files '" + files +
                  "'");
    }
    std::vector<std::unique_ptr<Energy>> experts;
    std::stringstream paths(files);
    std::string path;
    while (std::getline(paths, path, ',')) {
      auto network = std::make_shared<EnergyNetwork>(EnergyNetwork::Load(path));
      network->SetForwardPrecision(config.cnn.forward_precision);
      experts.push_back(std::make_unique<CnnEnergy>(network, config.cnn));
    }
    if (experts.size() == 1) return std::move(experts.front());
    return std::make_unique<MeanEnergy>(std::move(experts));
  }
  std::string known;
  for (const std::string& energy : EnergyNames()) {
    known += (known.empty() ? "" : ", ") + energy;
  }
  throw Error("unknown energy '" + name + "' (known: " + known + ")");
}

std::vector<std::string> EnergyNames() { return {"brachmann", "cnn"}; }

}  // namespace posesynth

#include "posesynth/energy/energy_factory.h"

#include <cmath>
#include <utility>

#include "posesynth/core/comma_list.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/mean_energy.h"

namespace posesynth {
namespace {

std::unique_ptr<Energy> MakeNamedEnergy(const std::string& name,
                                        const EnergyFactoryConfig& config) {
  if (name == "brachmann") {
    return std::make_unique<BrachmannEnergy>(config.brachmann);
  }
  if (name == "cnn") {
    if (config.cnn.weights_path.empty()) {
      throw Error("energy 'cnn' needs a weights file (CnnEnergyConfig)");
    }
    // Several files, comma-separated: the mean of their energies, over one
    // input where the networks share it.
    const std::string& files = config.cnn.weights_path;
    std::vector<std::shared_ptr<EnergyNetwork>> networks;
    for (const std::string& path : SplitCommas(files)) {
      if (path.empty()) {
        throw Error("energy 'cnn': an empty name in the weights files '" +
                    files + "'");
      }
      networks.push_back(
          std::make_shared<EnergyNetwork>(EnergyNetwork::Load(path)));
      networks.back()->SetForwardPrecision(config.cnn.forward_precision);
    }
    if (CnnEnergy::SameInput(networks)) {
      return std::make_unique<CnnEnergy>(std::move(networks), config.cnn);
    }
    std::vector<std::unique_ptr<Energy>> experts;
    for (std::shared_ptr<EnergyNetwork>& network : networks) {
      experts.push_back(
          std::make_unique<CnnEnergy>(std::move(network), config.cnn));
    }
    return std::make_unique<MeanEnergy>(std::move(experts));
  }
  if (name == "consensus") {
    return std::make_unique<ConsensusEnergy>(config.consensus);
  }
  std::string known;
  for (const std::string& energy : EnergyNames()) {
    known += (known.empty() ? "" : ", ") + energy;
  }
  throw Error("unknown energy '" + name + "' (known: " + known + ")");
}

}  // namespace

std::unique_ptr<Energy> MakeEnergy(const std::string& name,
                                   const EnergyFactoryConfig& config) {
  const double weight = config.consensus_weight;
  if (!std::isfinite(weight) || weight < 0.0) {
    throw Error("the consensus weight " + std::to_string(weight) +
                " is not a finite number >= 0");
  }
  std::unique_ptr<Energy> energy = MakeNamedEnergy(name, config);
  if (weight == 0.0 || name == "consensus") return energy;
  std::vector<std::unique_ptr<Energy>> terms;
  terms.push_back(std::move(energy));
  terms.push_back(std::make_unique<ConsensusEnergy>(config.consensus));
  return std::make_unique<MeanEnergy>(std::move(terms),
                                      std::vector<double>{1.0, weight});
}

std::vector<std::string> EnergyNames() {
  return {"brachmann", "cnn", "consensus"};
}

}  // namespace posesynth

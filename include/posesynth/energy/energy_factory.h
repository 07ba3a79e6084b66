#pragma once

#include <memory>
#include <string>
#include <vector>

#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/energy/cnn_energy.h"
#include "posesynth/energy/consensus_energy.h"
#include "posesynth/energy/energy.h"

namespace posesynth {

// What any energy the factory makes may need. Each energy reads its part.
struct EnergyFactoryConfig {
  BrachmannEnergyConfig brachmann;
  // cnn.weights_path: file of posesynth_train_cnn; cnn.brachmann: E_B of a
  // residual energy (usually the same as `brachmann`).
  CnnEnergyConfig cnn;
  ConsensusEnergyConfig consensus;
  // w > 0: every energy but "consensus" itself becomes E + w C, C the
  // ConsensusEnergy of `consensus` (MeanEnergy with weights 1 and w).
  double consensus_weight = 0.0;
};

// The energies by name: "brachmann" (BrachmannEnergy), "consensus"
// (ConsensusEnergy, a baseline on its own), "cnn" (CnnEnergy
// with the network of config.cnn.weights_path, computing in
// config.cnn.forward_precision; several comma-separated files give the
// mean of their energies: one CnnEnergy of all the networks where they take
// the same input, else the MeanEnergy of their CnnEnergies). Throws
// posesynth::Error naming the known energies for any other name, for a
// precision this machine lacks and for a consensus_weight that is negative or
// not finite. Each call makes a new instance (one per thread:
// energies render).
std::unique_ptr<Energy> MakeEnergy(const std::string& name,
                                   const EnergyFactoryConfig& config);

// The names MakeEnergy accepts.
std::vector<std::string> EnergyNames();

}  // namespace posesynth

#pragma once

#include <memory>
#include <string>
#include <vector>

#include "posesynth/cnn/cnn_input.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/energy/energy.h"
#include "posesynth/energy/object_renderer.h"

namespace posesynth {

struct CnnEnergyConfig {
  std::string weights_path;  // for MakeEnergy("cnn", ...)
  // For MakeEnergy("cnn", ...): the arithmetic of the loaded network's
  // forward pass (EnergyNetwork::SetForwardPrecision). A CnnEnergy made
  // from a network keeps that network's.
  CnnPrecision forward_precision = CnnPrecision::kFloat32;
  int max_triangles = 10000;  // the rendered mesh is decimated to this
  // Brachmann's energy in the residual energy, for weights whose header
  // gives it a weight (WeightsHeader::brachmann_weight > 0).
  BrachmannEnergyConfig brachmann;
};

// The learned energy of Krull et al. 2015, Sec. 3.3, E(H, x) = f(x, r(H);
// theta): the model is rendered at H in the window of ObjectWindow (the
// rule shared with BrachmannEnergy), sampled on an S x S grid with S the
// network's input size (100 in the paper: larger windows are downsampled,
// and smaller ones upsampled by the same nearest-neighbour sampling so that
// all poses of a batch share one input size; with the weights'
// CnnInputEncoding::supersampling k, each input pixel is the mean of the
// k x k pixels of the same window sampled on a kS x kS grid), and six
// channels are fed to the EnergyNetwork. At window pixel p, sampling image
// pixel q
// (WindowSamplePixel), with t_z the z of H's translation:
//   0 observed depth   D(q) - t_z in mm;   0 where q has no depth or lies
//                      outside the image
//   1 rendered depth   D_H(p) - t_z in mm; 0 where nothing is rendered
//                      (both depths in clipped diameters instead where the
//                      network's weights say so: CnnInputEncoding)
//   2 rendered mask    +1 where the object is rendered, -1 elsewhere
//   3 depth mask       +1 where D(q) > 0 (finite), -1 elsewhere and outside
//   4 probability      2 p(c | q) - 1 (the combined probability; -1 outside)
//   5 coordinates      |y_H(p) - y_t*(q)| / diameter with t* the tree of the
//                      highest p_t(c | q) among trees holding a coordinate
//                      at q; 1 (one diameter: no agreement) where p is
//                      rendered but no tree holds one or q is outside; 0
//                      where nothing is rendered
// A pose with an empty window (behind the camera) gets all channels of an
// empty rendering: only the observation channels carry information.
//
// Weights of posesynth's residual energy (WeightsHeader::brachmann_weight
// alpha > 0) complete Brachmann's energy instead of replacing it,
//   E(H) = alpha E_B(H) + f(x, r(H); theta),
// with E_B the BrachmannEnergy of config.brachmann.
//
// Several networks that take the same input make posesynth's ensemble (not
// in the paper), the mean of their energies,
//   E(H) = 1/n sum_i (alpha_i E_B(H) + f_i(x, r(H); theta_i))
//        = mean(alpha) E_B(H) + 1/n sum_i f_i(x, r(H); theta_i),
// which is MeanEnergy of their CnnEnergys with the renders of one: one
// render, one input and one E_B per pose, and n forward passes
// (docs/cnn_energy.md, "Two networks as one energy"). alpha is read from
// the networks' headers at each evaluation.
class CnnEnergy : public Energy {
 public:
  // The network is shared (Forward is const; training updates it between
  // evaluations). Throws posesynth::Error unless it takes six channels.
  CnnEnergy(std::shared_ptr<EnergyNetwork> network,
            const CnnEnergyConfig& config);
  // The ensemble. Throws posesynth::Error without networks, with a null one,
  // or unless all take six channels of one size and encoding.
  CnnEnergy(std::vector<std::shared_ptr<EnergyNetwork>> networks,
            const CnnEnergyConfig& config);

  double Evaluate(const Observation& observation, const Pose& pose) override;
  // All poses in batched forward passes.
  std::vector<double> EvaluateBatch(const Observation& observation,
                                    const std::vector<Pose>& poses) override;

  // The network inputs of the poses (one render each), for evaluation and
  // for the trainer's backward pass. Throws posesynth::Error when the
  // observation's images do not match its camera.
  CnnInput MakeInput(const Observation& observation,
                     const std::vector<Pose>& poses);

  // The networks' part of the energy on given inputs (MakeInput's, or made
  // from them): 1/n sum_i f_i(x; theta_i) per batch entry, without the
  // alpha E_B of residual weights.
  std::vector<double> NetworkEnergies(const CnnInput& input) const;

  // alpha E_B(H) of each pose (one Brachmann render each; alpha the mean of
  // the networks'): the part of the residual energy that training leaves
  // fixed; zeros for the paper's energy (alpha = 0), without rendering.
  std::vector<double> BrachmannTerm(const Observation& observation,
                                    const std::vector<Pose>& poses);

  // The window of pose H, sampled at the network's input size.
  RenderWindow Window(const Observation& observation, const Pose& pose) const;

  // Whether the networks (none null) take one input size and encoding: one
  // CnnEnergy can hold them all.
  static bool SameInput(
      const std::vector<std::shared_ptr<EnergyNetwork>>& networks);

  const std::vector<std::shared_ptr<EnergyNetwork>>& networks() const {
    return networks_;
  }

  static constexpr int kNumChannels = 6;

 private:
  void FillInput(const Observation& observation, const Pose& pose,
                 float* image);

  std::vector<std::shared_ptr<EnergyNetwork>> networks_;
  CnnEnergyConfig config_;
  int size_px_;
  int supersampling_;  // CnnInputEncoding::supersampling of the networks
  ObjectRenderer renderer_;
  std::unique_ptr<BrachmannEnergy> brachmann_;  // made on first use
};

}  // namespace posesynth

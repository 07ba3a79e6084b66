#pragma once

#include <vector>

#include "posesynth/energy/energy.h"
#include "posesynth/energy/object_renderer.h"

namespace posesynth {

// Weights and thresholds of BrachmannEnergy; the defaults are those chosen
// by cross-validation (apps/posesynth_tune_energy.cc) and kept in
// configs/paper.flags.
struct BrachmannEnergyConfig {
  double depth_weight = 1.0;              // lambda_depth
  double coordinate_weight = 1.0;         // lambda_coord
  double probability_weight = 1.0;        // lambda_obj
  double depth_threshold_mm = 50.0;       // tau_depth
  double coordinate_threshold_mm = 50.0;  // tau_coord
  double min_probability = 0.01;          // -log p truncated at -log(this)
  int window_px = 128;        // rendered window at most this many px a side
  int max_triangles = 10000;  // the rendered mesh is decimated to this
};

// The raw comparisons of one pose, before weighting and truncation, on the
// pixels of the rendered mask M_H (sampled on the window's grid). Kept apart
// so that cross-validation can re-weigh them without rendering again.
struct BrachmannResiduals {
  int mask_px = 0;     // |M_H|: rendered mask pixels, inside the image or not
  int outside_px = 0;  // mask pixels outside the image
  int num_trees = 0;
  // Per mask pixel inside the image with observed depth: |D_obs - D_H| mm.
  std::vector<float> depth_error_mm;
  // Per mask pixel inside the image and tree: |y_t - y_H| in mm, +inf where
  // the tree holds no coordinate; pixel-major (pixel * num_trees + tree).
  std::vector<float> coordinate_error_mm;
  // Per mask pixel inside the image and tree: p_t(c | pixel).
  std::vector<float> probability;
};

// The energy of Brachmann et al. 2014 (ECCV, Sec. 3.2, "energy function";
// reviewed in Krull et al. 2015, Sec. 2.1): render the model at H, compare
// inside the rendered mask M_H and divide by its area,
//   E(H) = lambda_depth E_depth + lambda_coord E_coord + lambda_obj E_obj,
//   E_depth = 1/|M_H| sum_{p in M_H, D(p) > 0} min(|D(p) - D_H(p)|,
//   tau_d)/tau_d E_coord = 1/(|M_H| |T|) sum_p sum_t min(|y_t(p) - y_H(p)|^2,
//   tau_y^2)/tau_y^2 E_obj   = 1/(|M_H| |T|) sum_p sum_t min(-log p_t(c|p),
//   tau_o) / tau_o,
//             tau_o = -log(min_probability),
// with y_t(p) the coordinate of tree t (per tree, as Brachmann 2014's sum
// over the trees; a missing coordinate costs the maximum, 1), p_t the
// tree's object probability (the combined one when the prediction holds no
// per-tree probabilities), D the observed and D_H the rendered depth. Each
// term lies in [0, 1]. A mask pixel outside the image costs the maximum in
// every term; a pose whose mask is empty (behind the camera, nothing in
// view) gets max_energy() = lambda_depth + lambda_coord + lambda_obj, the
// largest value E takes.
//
// Rendering uses a decimated mesh in the window of ObjectWindow (at most
// window_px a side, sampled as CutOut samples the observation).
class BrachmannEnergy : public Energy {
 public:
  // Throws posesynth::Error on negative weights, non-positive thresholds or
  // min_probability outside (0, 1).
  explicit BrachmannEnergy(const BrachmannEnergyConfig& config);

  double Evaluate(const Observation& observation, const Pose& pose) override;

  // The comparisons of E(H) before weighting (one render).
  BrachmannResiduals ComputeResiduals(const Observation& observation,
                                      const Pose& pose);
  // E from residuals under a config's weights and thresholds.
  static double Combine(const BrachmannResiduals& residuals,
                        const BrachmannEnergyConfig& config);
  // The three terms E_depth, E_coord, E_obj in [0, 1] (each 1 for an empty
  // mask) for the given thresholds.
  static void Terms(const BrachmannResiduals& residuals,
                    const BrachmannEnergyConfig& config, double* depth_term,
                    double* coordinate_term, double* probability_term);

  double max_energy() const;
  const BrachmannEnergyConfig& config() const { return config_; }

 private:
  BrachmannEnergyConfig config_;
  ObjectRenderer renderer_;
};

}  // namespace posesynth

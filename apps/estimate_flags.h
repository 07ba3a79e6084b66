#pragma once

// The command-line settings of the pose estimator (RANSAC hypotheses,
// refinement schemes, energies), shared by the apps that run it. Defined in
// a header because each app is one translation unit; include it once.

#include <gflags/gflags.h>

#include <cmath>
#include <memory>
#include <string>

#include "posesynth/cnn/energy_network.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/energy_factory.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/pose_estimator.h"

// The flags start from the library's config structs, the one source of the
// defaults (defined, so initialised, before the flags below); the paper's
// values and posesynth's choices are set in configs/.
namespace posesynth::flag_defaults {
const PoseEstimatorConfig kEstimator;
const BrachmannEnergyConfig kBrachmann;
}  // namespace posesynth::flag_defaults

// Hypotheses (Brachmann et al. 2014, Sec. 3.3).
DEFINE_int32(num_hypotheses,
             posesynth::flag_defaults::kEstimator.hypotheses.num_hypotheses,
             "RANSAC hypotheses kept");
DEFINE_int64(hypothesis_max_attempts,
             posesynth::flag_defaults::kEstimator.hypotheses.max_attempts,
             "pixel triplets drawn at most");
DEFINE_double(
    hypothesis_max_residual_diameters,
    posesynth::flag_defaults::kEstimator.hypotheses.max_residual_diameters,
    "keep a hypothesis when its 3 pairs agree within this many "
    "diameters");
DEFINE_double(
    hypothesis_radius_diameters,
    posesynth::flag_defaults::kEstimator.hypotheses.sample_radius_diameters,
    "2nd and 3rd pixel within this many projected diameters");
DEFINE_int32(preemptive_keep,
             posesynth::flag_defaults::kEstimator.hypotheses.preemptive.keep,
             "hypotheses of most consensus on sampled correspondences that "
             "the energy scores (0: all; estimate/preemptive_ranking.h)");
DEFINE_int32(
    preemptive_samples,
    posesynth::flag_defaults::kEstimator.hypotheses.preemptive.num_samples,
    "correspondences the consensus of --preemptive_keep counts on");
DEFINE_double(
    preemptive_inlier_mm,
    posesynth::flag_defaults::kEstimator.hypotheses.preemptive.inlier_mm,
    "a correspondence within this distance of a hypothesis agrees with it");
// Refinement (Brachmann et al. 2014, Sec. 3.3).
DEFINE_string(refinement,
              posesynth::flag_defaults::kEstimator.refinement_scheme.c_str(),
              "refinement scheme (none, inlier, ...)");
DEFINE_int32(inlier_num_refined,
             posesynth::flag_defaults::kEstimator.refinement.inlier_num_refined,
             "hypotheses refined by 'inlier'");
DEFINE_double(
    inlier_threshold_mm,
    posesynth::flag_defaults::kEstimator.refinement.inlier_threshold_mm,
    "inlier distance");
DEFINE_int32(inlier_max_steps,
             posesynth::flag_defaults::kEstimator.refinement.inlier_max_steps,
             "re-estimations per hypothesis");
DEFINE_int32(inlier_min_inliers,
             posesynth::flag_defaults::kEstimator.refinement.inlier_min_inliers,
             "stop below this many inliers");
DEFINE_int32(inlier_window_px,
             posesynth::flag_defaults::kEstimator.refinement.inlier_window_px,
             "mask window for the inlier search, px");
// Energy.
DEFINE_string(energy, "brachmann",
              "energy (brachmann, cnn, consensus; posesynth_estimate also "
              "takes oracle: "
              "the truth's error, a diagnostic of the search's ceiling)");
DEFINE_double(brachmann_depth_weight,
              posesynth::flag_defaults::kBrachmann.depth_weight,
              "lambda_depth");
DEFINE_double(brachmann_coordinate_weight,
              posesynth::flag_defaults::kBrachmann.coordinate_weight,
              "lambda_coord");
DEFINE_double(brachmann_probability_weight,
              posesynth::flag_defaults::kBrachmann.probability_weight,
              "lambda_obj");
DEFINE_double(brachmann_depth_threshold_mm,
              posesynth::flag_defaults::kBrachmann.depth_threshold_mm,
              "tau_depth, mm");
DEFINE_double(brachmann_coordinate_threshold_mm,
              posesynth::flag_defaults::kBrachmann.coordinate_threshold_mm,
              "tau_coord, mm");
DEFINE_double(brachmann_min_probability,
              posesynth::flag_defaults::kBrachmann.min_probability,
              "-log p truncated at -log(this)");
DEFINE_int32(brachmann_window_px,
             posesynth::flag_defaults::kBrachmann.window_px,
             "rendered window, px a side at most");
DEFINE_int32(energy_max_triangles,
             posesynth::flag_defaults::kBrachmann.max_triangles,
             "meshes rendered inside energies are decimated to this");
DEFINE_string(cnn_weights, "",
              "energy cnn: weights file written by posesynth_train_cnn; "
              "several, comma-separated: the mean of their energies "
              "(posesynth's ensemble; one input for all where they share "
              "it)");
DEFINE_string(cnn_precision, "fp32",
              "energy cnn of posesynth_estimate and posesynth_ablate: "
              "arithmetic of the network, fp32 or bf16 (the convolutions "
              "C2..C4 in bfloat16; needs a CPU with AVX512-BF16; "
              "docs/performance.md); training and tuning stay fp32");
DEFINE_double(consensus_weight, 0.0,
              "w > 0: the energy becomes E + w C, C the share of the "
              "forest's evidence the pose leaves unexplained "
              "(energy/consensus_energy.h; docs/cnn_energy_probe.md)");
DEFINE_double(consensus_inlier_mm, posesynth::ConsensusEnergyConfig().inlier_mm,
              "consensus: distance at which a correspondence stops counting, "
              "mm");
DEFINE_int32(consensus_stride_px, posesynth::ConsensusEnergyConfig().stride_px,
             "consensus: the evidence is read on every n-th pixel");
DEFINE_string(search_energy, "",
              "energy of the search (hypotheses, refinement); --energy then "
              "only chooses among the refined candidates (empty: --energy "
              "searches too)");

// The schemes' own settings (see configs/paper.flags, section estimate:
// refinement schemes).
DEFINE_int32(
    ceres_max_iterations,
    posesynth::flag_defaults::kEstimator.refinement.ceres.max_iterations,
    "L-BFGS iterations of the Ceres stage");
DEFINE_int32(ceres_max_energy_evaluations,
             posesynth::flag_defaults::kEstimator.refinement.ceres
                 .max_energy_evaluations,
             "energy evaluations of one Ceres refinement");
DEFINE_double(
    ceres_stencil_step_px,
    posesynth::flag_defaults::kEstimator.refinement.ceres.stencil_step_px,
    "central-difference step, pixels of silhouette motion");
DEFINE_string(ceres_fixed_axes, "",
              "tangent axes the Ceres stage leaves at their start, a comma "
              "list of rx,ry,rz,tx,ty,tz (docs/cnn_energy_probe.md: tz for "
              "the learned energies)");
DEFINE_int32(ceres_num_starts,
             posesynth::flag_defaults::kEstimator.refinement.ceres_num_starts,
             "scheme ceres: hypotheses refined");
DEFINE_int32(anneal_num_chains,
             posesynth::flag_defaults::kEstimator.refinement.anneal.num_chains,
             "scheme anneal: distinct starts");
DEFINE_int32(anneal_steps,
             posesynth::flag_defaults::kEstimator.refinement.anneal.steps,
             "scheme anneal: Metropolis steps per chain");
DEFINE_double(
    anneal_initial_temperature,
    posesynth::flag_defaults::kEstimator.refinement.anneal.initial_temperature,
    "scheme anneal: initial temperature / hypothesis energy spread");
DEFINE_double(
    anneal_final_temperature,
    posesynth::flag_defaults::kEstimator.refinement.anneal.final_temperature,
    "scheme anneal: final temperature / hypothesis energy spread");

namespace posesynth {

// The network arithmetic of --cnn_precision. Throws posesynth::Error naming
// the flag for a value other than fp32 and bf16, and for bf16 where
// EnergyNetwork::BFloat16Supported() is false (it would be emulated,
// several times slower).
inline CnnPrecision CnnPrecisionFromFlags() {
  if (FLAGS_cnn_precision == "fp32") return CnnPrecision::kFloat32;
  if (FLAGS_cnn_precision != "bf16") {
    throw Error("--cnn_precision must be fp32 or bf16, not '" +
                FLAGS_cnn_precision + "'");
  }
  if (!EnergyNetwork::BFloat16Supported()) {
    throw Error(
        "--cnn_precision=bf16 needs a CPU with AVX512-BF16 and libtorch "
        "with oneDNN, which this machine lacks: use fp32");
  }
  return CnnPrecision::kBFloat16;
}

inline EnergyFactoryConfig EnergyConfigFromFlags() {
  EnergyFactoryConfig config;
  BrachmannEnergyConfig& b = config.brachmann;
  b.depth_weight = FLAGS_brachmann_depth_weight;
  b.coordinate_weight = FLAGS_brachmann_coordinate_weight;
  b.probability_weight = FLAGS_brachmann_probability_weight;
  b.depth_threshold_mm = FLAGS_brachmann_depth_threshold_mm;
  b.coordinate_threshold_mm = FLAGS_brachmann_coordinate_threshold_mm;
  b.min_probability = FLAGS_brachmann_min_probability;
  b.window_px = FLAGS_brachmann_window_px;
  b.max_triangles = FLAGS_energy_max_triangles;
  config.cnn.weights_path = FLAGS_cnn_weights;
  config.cnn.forward_precision = CnnPrecisionFromFlags();
  config.cnn.max_triangles = FLAGS_energy_max_triangles;
  // The same E_B in a residual CNN energy as on its own.
  config.cnn.brachmann = b;
  if (!std::isfinite(FLAGS_consensus_weight) || FLAGS_consensus_weight < 0.0 ||
      !(FLAGS_consensus_inlier_mm > 0.0) || FLAGS_consensus_stride_px < 1) {
    throw Error(
        "--consensus_weight must be a finite number >= 0, "
        "--consensus_inlier_mm > 0 and --consensus_stride_px >= 1");
  }
  config.consensus.inlier_mm = FLAGS_consensus_inlier_mm;
  config.consensus.stride_px = FLAGS_consensus_stride_px;
  config.consensus_weight = FLAGS_consensus_weight;
  return config;
}

// The energy of --search_energy, or null when the flag is empty.
inline std::unique_ptr<Energy> SearchEnergyFromFlags() {
  if (FLAGS_search_energy.empty()) return nullptr;
  return MakeEnergy(FLAGS_search_energy, EnergyConfigFromFlags());
}

inline PoseEstimatorConfig EstimatorConfigFromFlags() {
  PoseEstimatorConfig config;
  config.hypotheses.num_hypotheses = FLAGS_num_hypotheses;
  config.hypotheses.max_attempts = FLAGS_hypothesis_max_attempts;
  config.hypotheses.max_residual_diameters =
      FLAGS_hypothesis_max_residual_diameters;
  config.hypotheses.sample_radius_diameters = FLAGS_hypothesis_radius_diameters;
  config.hypotheses.preemptive.keep = FLAGS_preemptive_keep;
  config.hypotheses.preemptive.num_samples = FLAGS_preemptive_samples;
  config.hypotheses.preemptive.inlier_mm = FLAGS_preemptive_inlier_mm;
  config.refinement_scheme = FLAGS_refinement;
  config.refinement.inlier_num_refined = FLAGS_inlier_num_refined;
  config.refinement.inlier_threshold_mm = FLAGS_inlier_threshold_mm;
  config.refinement.inlier_max_steps = FLAGS_inlier_max_steps;
  config.refinement.inlier_min_inliers = FLAGS_inlier_min_inliers;
  config.refinement.inlier_window_px = FLAGS_inlier_window_px;
  config.refinement.inlier_max_triangles = FLAGS_energy_max_triangles;
  config.refinement.ceres.max_iterations = FLAGS_ceres_max_iterations;
  config.refinement.ceres.max_energy_evaluations =
      FLAGS_ceres_max_energy_evaluations;
  config.refinement.ceres.stencil_step_px = FLAGS_ceres_stencil_step_px;
  try {
    config.refinement.ceres.fixed_axes =
        ParseTangentAxes(FLAGS_ceres_fixed_axes);
  } catch (const Error& error) {
    throw Error(std::string("--ceres_fixed_axes: ") + error.what());
  }
  config.refinement.ceres_num_starts = FLAGS_ceres_num_starts;
  config.refinement.anneal.num_chains = FLAGS_anneal_num_chains;
  config.refinement.anneal.steps = FLAGS_anneal_steps;
  config.refinement.anneal.initial_temperature =
      FLAGS_anneal_initial_temperature;
  config.refinement.anneal.final_temperature = FLAGS_anneal_final_temperature;
  return config;
}

}  // namespace posesynth

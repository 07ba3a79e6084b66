#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "posesynth/core/rng.h"
#include "posesynth/energy/energy.h"
#include "posesynth/estimate/hypothesis_generator.h"
#include "posesynth/estimate/refinement_scheme.h"
#include "posesynth/estimate/refinement_scheme_factory.h"

namespace posesynth {

// How the PoseEstimator runs: the hypothesis stage and the refinement scheme
// (by name, see MakeRefinementScheme) with its settings.
struct PoseEstimatorConfig {
  HypothesisConfig hypotheses;
  std::string refinement_scheme = "inlier";
  RefinementConfig refinement;
};

// What one estimate cost: seconds per stage and energy evaluations.
struct EstimateStats {
  double hypotheses_s = 0.0;        // RANSAC sampling and Kabsch
  double scoring_s = 0.0;           // the energy of every hypothesis
  double refinement_s = 0.0;        // the refinement scheme
  int64_t hypothesis_attempts = 0;  // triplets drawn
  int64_t num_hypotheses = 0;       // hypotheses kept
  int64_t energy_evaluations = 0;   // poses scored by the energy, all stages
  int64_t renders = 0;              // render passes of the energy
  // With a search energy (see PoseEstimator): its poses scored and renders.
  int64_t search_evaluations = 0;
  int64_t search_renders = 0;

  double total_s() const { return hypotheses_s + scoring_s + refinement_s; }
};

// The result of PoseEstimator::Estimate.
struct EstimateResult {
  ScoredPose estimate;
  EstimateStats stats;
};

// The optimisation scheme of Brachmann et al. 2014, used unchanged by Krull
// et al. 2015 (Sec. 3.5) with their own energy: RANSAC hypotheses from the
// forest's 3D-3D correspondences, each scored by the energy, then a
// refinement scheme; the pose of lowest energy is the estimate.
//
// The stages are separate methods so that the same scored hypotheses can be
// refined by several schemes (ablations) and so that training can run the
// inference with its current energy:
//   std::vector<ScoredPose> scored = estimator.ScoredHypotheses(obs, rng);
//   ScoredPose a = estimator.Refine(obs, scored, rng);              // config's
//   ScoredPose b = estimator.Refine(obs, scored, *other_scheme, rng);
//   EstimateResult r = estimator.Estimate(obs, rng);               // both
//
// With a search energy (posesynth's cascade, not in the paper), the search
// runs on it and the energy only decides: the search energy scores the
// hypotheses and drives the refinement scheme, and the energy rescores the
// scheme's candidates (RefinementScheme::Candidates: for "inlier", the
// inlier_num_refined refined hypotheses) and keeps the lowest. With
// Brachmann's energy searching and the CNN deciding, the CNN evaluates
// inlier_num_refined poses per object instead of every hypothesis and every
// refinement step.
//
// The energies are not owned: the caller keeps them alive. An estimator (like
// its energies and scheme, which render) is used by one thread at a time:
// make one per thread.
class PoseEstimator {
 public:
  // Throws posesynth::Error for an unknown refinement scheme or a config
  // that cannot work (see HypothesisConfig). search_energy: null, or the
  // energy of the search (see above).
  PoseEstimator(const PoseEstimatorConfig& config, Energy& energy,
                Energy* search_energy = nullptr);
  ~PoseEstimator();

  // The hypotheses of the RANSAC stage scored by the search energy (the
  // energy, if none; one batched call), sorted by increasing energy. Empty when
  // the prediction gives no usable correspondences. Adds its time and costs to
  // *stats if given.
  std::vector<ScoredPose> ScoredHypotheses(const Observation& observation,
                                           Rng& rng,
                                           EstimateStats* stats = nullptr);

  // Runs the config's scheme, or `scheme`, on hypotheses sorted as
  // ScoredHypotheses returns them (non-empty); with a search energy, returns
  // the scheme's candidate of lowest energy, scored by the energy. Adds its
  // time and energy evaluations to *stats if given.
  ScoredPose Refine(const Observation& observation,
                    const std::vector<ScoredPose>& hypotheses, Rng& rng,
                    EstimateStats* stats = nullptr);
  ScoredPose Refine(const Observation& observation,
                    const std::vector<ScoredPose>& hypotheses,
                    RefinementScheme& scheme, Rng& rng,
                    EstimateStats* stats = nullptr);

  // ScoredHypotheses then Refine. Throws posesynth::Error when no hypothesis
  // could be made (no pixel with object probability, depth and coordinates).
  EstimateResult Estimate(const Observation& observation, Rng& rng);

  const PoseEstimatorConfig& config() const { return config_; }
  Energy& energy() { return energy_; }
  // The search energy, or the energy when there is none.
  Energy& search_energy() { return search_energy_ ? *search_energy_ : energy_; }
  RefinementScheme& scheme() { return *scheme_; }

 private:
  PoseEstimatorConfig config_;
  Energy& energy_;
  Energy* search_energy_;
  std::unique_ptr<RefinementScheme> scheme_;
};

}  // namespace posesynth

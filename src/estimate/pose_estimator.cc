#include "posesynth/estimate/pose_estimator.h"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// Adds what `energy` cost since `before` to the counters of *stats.
void AddCost(const Energy& energy, const EnergyCost& before,
             int64_t* evaluations, int64_t* renders) {
  *evaluations += energy.cost().evaluations - before.evaluations;
  *renders += energy.cost().renders - before.renders;
}

}  // namespace

PoseEstimator::PoseEstimator(const PoseEstimatorConfig& config, Energy& energy,
                             Energy* search_energy)
    : config_(config),
      energy_(energy),
      search_energy_(search_energy == &energy ? nullptr : search_energy),
      scheme_(
          MakeRefinementScheme(config.refinement_scheme, config.refinement)) {}

PoseEstimator::~PoseEstimator() = default;

std::vector<ScoredPose> PoseEstimator::ScoredHypotheses(
    const Observation& observation, Rng& rng, EstimateStats* stats) {
  auto start = std::chrono::steady_clock::now();
  const Hypotheses hypotheses =
      GenerateHypotheses(observation, config_.hypotheses, rng);
  const double hypotheses_s = SecondsSince(start);

  start = std::chrono::steady_clock::now();
  Energy& search = search_energy();
  const EnergyCost before = search.cost();
  const std::vector<double> energies =
      hypotheses.poses.empty()
          ? std::vector<double>()
          : search.EvaluateBatch(observation, hypotheses.poses);
  std::vector<ScoredPose> scored(hypotheses.poses.size());
  for (size_t i = 0; i < scored.size(); ++i) {
    scored[i] = ScoredPose{hypotheses.poses[i], energies[i]};
  }
  // Stable, so that equal energies keep the order in which they were drawn.
  std::stable_sort(scored.begin(), scored.end(),
                   [](const ScoredPose& a, const ScoredPose& b) {
                     return a.energy < b.energy;
                   });
  if (stats) {
    stats->hypotheses_s += hypotheses_s;
    stats->scoring_s += SecondsSince(start);
    stats->hypothesis_attempts += hypotheses.attempts;
    stats->num_hypotheses += static_cast<int64_t>(hypotheses.poses.size());
    if (search_energy_) {
      AddCost(search, before, &stats->search_evaluations,
              &stats->search_renders);
    } else {
      AddCost(search, before, &stats->energy_evaluations, &stats->renders);
    }
  }
  return scored;
}

ScoredPose PoseEstimator::Refine(const Observation& observation,
                                 const std::vector<ScoredPose>& hypotheses,
                                 Rng& rng, EstimateStats* stats) {
  return Refine(observation, hypotheses, *scheme_, rng, stats);
}

ScoredPose PoseEstimator::Refine(const Observation& observation,
                                 const std::vector<ScoredPose>& hypotheses,
                                 RefinementScheme& scheme, Rng& rng,
                                 EstimateStats* stats) {
  if (hypotheses.empty()) {
    throw Error("PoseEstimator::Refine: no hypotheses to refine");
  }
  const auto start = std::chrono::steady_clock::now();
  const EnergyCost before = energy_.cost();
  ScoredPose result;
  if (!search_energy_) {
    result = scheme.Refine(observation, energy_, hypotheses, rng);
  } else {
    const EnergyCost search_before = search_energy_->cost();
    const std::vector<ScoredPose> candidates =
        scheme.Candidates(observation, *search_energy_, hypotheses, rng);
    if (stats) {
      AddCost(*search_energy_, search_before, &stats->search_evaluations,
              &stats->search_renders);
    }
    std::vector<Pose> poses;
    for (const ScoredPose& candidate : candidates) {
      poses.push_back(candidate.pose);
    }
    const std::vector<double> energies =
        energy_.EvaluateBatch(observation, poses);
    const size_t best =
        std::min_element(energies.begin(), energies.end()) - energies.begin();
    result = ScoredPose{poses[best], energies[best]};
  }
  if (stats) {
    stats->refinement_s += SecondsSince(start);
    AddCost(energy_, before, &stats->energy_evaluations, &stats->renders);
  }
  return result;
}

EstimateResult PoseEstimator::Estimate(const Observation& observation,
                                       Rng& rng) {
  EstimateResult result;
  const std::vector<ScoredPose> hypotheses =
      ScoredHypotheses(observation, rng, &result.stats);
  if (hypotheses.empty()) {
    throw Error(
        "PoseEstimator: no hypothesis for object " +
        std::to_string(observation.model ? observation.model->obj_id : 0) +
        " (no pixel with object probability, depth and coordinates)");
  }
  result.estimate = Refine(observation, hypotheses, rng, &result.stats);
  return result;
}

}  // namespace posesynth

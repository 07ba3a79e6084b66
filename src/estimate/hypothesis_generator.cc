#include "posesynth/estimate/hypothesis_generator.h"

#include "posesynth/core/error.h"
#include "posesynth/estimate/correspondence_sampler.h"
#include "posesynth/estimate/hypothesis_ransac.h"
#include "posesynth/estimate/rigid_transform_estimator.h"

namespace posesynth {

Hypotheses GenerateHypotheses(const Observation& observation,
                              const HypothesisConfig& config, Rng& rng) {
  if (config.num_hypotheses < 1 ||
      config.max_attempts < config.num_hypotheses ||
      !(config.max_residual_diameters > 0) ||
      !(config.sample_radius_diameters > 0) ||
      !(config.min_separation_px >= 0)) {
    throw Error(
        "GenerateHypotheses: the config needs num_hypotheses >= 1, "
        "max_attempts >= num_hypotheses and positive thresholds");
  }
  CorrespondenceSampler sampler(observation, config.sample_radius_diameters,
                                config.min_separation_px);
  Hypotheses hypotheses;
  if (sampler.empty()) return hypotheses;
  HypothesisRansacOptions options;
  options.num_hypotheses = config.num_hypotheses;
  options.max_attempts = config.max_attempts;
  options.max_residual =
      config.max_residual_diameters * observation.model->info.diameter_mm;
  HypothesisRansacReport<RigidTransformEstimator> report =
      HypothesisRansac<RigidTransformEstimator>(options, sampler, rng);
  hypotheses.poses =
      KeepMostConsistent(report.models, sampler, config.preemptive, rng);
  hypotheses.attempts = report.attempts;
  return hypotheses;
}

}  // namespace posesynth

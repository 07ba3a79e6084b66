#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "posesynth/core/rng.h"

namespace posesynth {

// The generic hypothesis loop of RANSAC as Brachmann et al. 2014 use it
// (Sec. 3.3): models are not ranked by consensus here but kept when they fit
// their own minimal sample; the energy ranks them afterwards.
//
//   repeat until num_hypotheses models are kept or max_attempts samples drawn:
//     (X, Y) <- sampler.Sample(rng)            // Estimator::kMinNumSamples
//     pairs for M in Estimator::Estimate(X, Y):
//       keep M if max_i Estimator::Residuals(X, Y, M)_i <= max_residual
//
// Estimator: the concept of RigidTransformEstimator (X_t, Y_t, M_t,
// kMinNumSamples, Estimate, Residuals). Sampler: a class with
//   bool Sample(Rng&, std::vector<X_t>*, std::vector<Y_t>*)
// that fills kMinNumSamples pairs, or returns false when its draw failed
// (that attempt counts).
struct HypothesisRansacOptions {
  int num_hypotheses = 210;
  int64_t max_attempts = 210000;
  double max_residual = 0.0;
};

template <typename Estimator>
struct HypothesisRansacReport {
  std::vector<typename Estimator::M_t> models;
  int64_t attempts = 0;
};

template <typename Estimator, typename Sampler>
HypothesisRansacReport<Estimator> HypothesisRansac(
    const HypothesisRansacOptions& options, Sampler& sampler, Rng& rng) {
  HypothesisRansacReport<Estimator> report;
  std::vector<typename Estimator::X_t> x;
  std::vector<typename Estimator::Y_t> y;
  std::vector<double> residuals;
  while (static_cast<int>(report.models.size()) < options.num_hypotheses &&
         report.attempts < options.max_attempts) {
    ++report.attempts;
    x.clear();
    y.clear();
    if (!sampler.Sample(rng, &x, &y)) continue;
    for (const typename Estimator::M_t& model : Estimator::Estimate(x, y)) {
      Estimator::Residuals(x, y, model, &residuals);
      if (*std::max_element(residuals.begin(), residuals.end()) <=
          options.max_residual) {
        report.models.push_back(model);
        break;
      }
    }
  }
  return report;
}

}  // namespace posesynth

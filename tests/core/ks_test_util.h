#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace posesynth::testing {

// The Kolmogorov-Smirnov statistic D = sup |F_n(x) - F(x)| of samples against
// a continuous CDF F. For n samples, D > 1.63 / sqrt(n) rejects F at the 1%
// level (the asymptotic Kolmogorov quantile).
inline double KolmogorovSmirnovStatistic(
    std::vector<double> samples, const std::function<double(double)>& cdf) {
  std::sort(samples.begin(), samples.end());
  const double n = static_cast<double>(samples.size());
  double d = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const double f = cdf(samples[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}

inline double KolmogorovSmirnovThreshold1Percent(size_t n) {
  return 1.63 / std::sqrt(static_cast<double>(n));
}

}  // namespace posesynth::testing

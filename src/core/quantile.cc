#include "posesynth/core/quantile.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

double Quantile(std::vector<double> values, double q) {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw Error("Quantile: q must lie in [0, 1], got " + std::to_string(q));
  }
  if (values.empty()) return 0.0;
  const double position = q * (values.size() - 1);
  const size_t low = static_cast<size_t>(std::floor(position));
  const size_t high = std::min(low + 1, values.size() - 1);
  std::nth_element(values.begin(), values.begin() + low, values.end());
  const double v_low = values[low];
  const double v_high =
      high == low ? v_low
                  : *std::min_element(values.begin() + low + 1, values.end());
  return v_low + (position - low) * (v_high - v_low);
}

}  // namespace posesynth

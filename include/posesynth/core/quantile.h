#pragma once

#include <vector>

namespace posesynth {

// The q-quantile of `values` by linear interpolation between order
// statistics: with v_0 <= ... <= v_{n-1} and p = q (n - 1),
//   Q(q) = v_floor(p) + (p - floor(p)) (v_floor(p)+1 - v_floor(p)),
// so Q(0.5) is the median (the mean of the middle two for even n), Q(0)
// the minimum and Q(1) the maximum. 0 for no values. Throws
// posesynth::Error for q outside [0, 1].
double Quantile(std::vector<double> values, double q);

}  // namespace posesynth

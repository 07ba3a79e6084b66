#pragma once

#include <Eigen/Core>
#include <vector>

namespace posesynth {

// The dominant mode of a set of 3D object coordinates (Brachmann et al. 2014,
// Sec. 3.1: each leaf keeps, per object, the largest mode of its samples'
// coordinates found by mean-shift).
struct CoordinateMode {
  Eigen::Vector3f center_mm = Eigen::Vector3f::Zero();
  // Root mean square distance of the supporting points from the centre.
  float spread_mm = 0.0f;
  // Points within one bandwidth of the centre.
  int support = 0;
};

// Mean-shift with a Gaussian kernel of the given bandwidth h:
//   m <- sum_i w_i x_i / sum_i w_i,   w_i = exp(-|x_i - m|^2 / (2 h^2)),
// run from up to max_starts points spread evenly over the input until the
// step is below 0.01 h (at most 100 steps). Returns the converged mode with
// the largest support (the first on ties). Deterministic; points must not
// be empty.
CoordinateMode FindLargestMode(const std::vector<Eigen::Vector3f>& points_mm,
                               double bandwidth_mm, int max_starts = 32);

}  // namespace posesynth

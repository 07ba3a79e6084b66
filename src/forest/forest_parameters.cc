#include "posesynth/forest/forest_parameters.h"

#include <sstream>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

void Require(bool condition, const std::string& what) {
  if (!condition) throw Error("forest parameters: " + what);
}

}  // namespace

void ForestParameters::Validate() const {
  Require(num_trees >= 1, "num_trees must be at least 1");
  Require(max_depth >= 1 && max_depth <= 256, "max_depth must lie in [1, 256]");
  Require(min_samples_per_node >= 1, "min_samples_per_node must be >= 1");
  Require(features_per_node >= 1, "features_per_node must be >= 1");
  Require(thresholds_per_feature >= 1, "thresholds_per_feature must be >= 1");
  Require(max_offset_pxm > 0.0, "max_offset_pxm must be positive");
  Require(cells_per_axis >= 1 && cells_per_axis <= 32,
          "cells_per_axis must lie in [1, 32]");
  Require(mean_shift_bandwidth_mm > 0.0,
          "mean_shift_bandwidth_mm must be positive");
  probe_smoothing.Validate();
}

std::string ForestParameters::ToString() const {
  std::ostringstream out;
  out << "num_trees=" << num_trees << " max_depth=" << max_depth
      << " min_samples_per_node=" << min_samples_per_node
      << " features_per_node=" << features_per_node
      << " thresholds_per_feature=" << thresholds_per_feature
      << " max_offset_pxm=" << max_offset_pxm
      << " cells_per_axis=" << cells_per_axis
      << " mean_shift_bandwidth_mm=" << mean_shift_bandwidth_mm << " "
      << probe_smoothing.ToString();
  return out.str();
}

}  // namespace posesynth

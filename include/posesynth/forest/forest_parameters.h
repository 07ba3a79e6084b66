#pragma once

#include <string>

#include "posesynth/forest/probe_smoothing.h"

namespace posesynth {

// The training parameters of the joint classification-regression forest of
// Brachmann et al. 2014 (ECCV), Sec. 3 and 5: the paper's values are the
// defaults (configs/paper.flags, section "forest").
struct ForestParameters {
  int num_trees = 3;
  int max_depth = 64;
  // A node is split only when both children keep at least this many samples.
  int min_samples_per_node = 50;
  // Random pixel-pair features tried at each node.
  int features_per_node = 1000;
  // Thresholds tried per feature: responses of randomly drawn node samples.
  int thresholds_per_feature = 10;
  // Offsets d of the pixel-pair features are drawn uniformly from
  // [-max_offset_pxm, max_offset_pxm]^2, in pixel * metre.
  double max_offset_pxm = 20.0;
  // The split objective quantises each object's bounding box into
  // cells_per_axis^3 cells; the joint label is background or (object, cell).
  int cells_per_axis = 5;
  // Gaussian kernel of the mean-shift that finds the leaf modes.
  double mean_shift_bandwidth_mm = 25.0;
  // The filters of the images the features probe (posesynth's; none in
  // Brachmann et al. 2014). Training images must have been filtered alike.
  ProbeSmoothing probe_smoothing;

  // Throws posesynth::Error naming the parameter that is out of range.
  void Validate() const;
  // One line "num_trees=3 max_depth=64 ..." for logs and statistics.
  std::string ToString() const;
};

}  // namespace posesynth

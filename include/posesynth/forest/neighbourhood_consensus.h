#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "posesynth/forest/forest_prediction.h"

namespace posesynth {

// A filter of the forest's prediction by each pixel's neighbourhood
// (posesynth's addition; Brachmann et al. 2014 use every pixel's leaves as
// they are). A leaf holds one coordinate, so a tree's coordinate image is
// constant over the pixels that share a leaf and jumps between leaves, and a
// pixel whose probes went astray lands in a leaf of an unrelated part of the
// object, or of another class. The true coordinates are a smooth function of
// the surface and the objects cover regions, not single pixels, so every
// pixel p with depth takes the consensus of the pixels with depth in the
// (2 r + 1)^2 window W(p) around it:
//  - probabilities first (when smooth_probability): the combined p(c | p)
//    and each tree's p_t(c | p) become their mean over the pixels with depth
//    of W(p);
//  - then coordinates, where p is likely the object (p(c | p) >=
//    min_probability; the others keep theirs, lest pixels beside the object
//    take its coordinates): with S the coordinates of all trees at the
//    likely pixels q of W(p),
//      m = the per-axis median of S,
//      y = mean { s in S : |s - m| <= inlier_mm },
//    which blends neighbouring leaves into gradients and outvotes lone
//    outliers. A tree keeps NaN where its leaf holds no mode (it does not
//    vote for the object there), and the pixel keeps its coordinates where
//    the inliers are empty.
// The defaults are posesynth's choices, measured on held-out tables
// (docs/forest.md); the radius is off by default.
struct NeighbourhoodConsensus {
  int radius_px = 0;  // r; 0: off
  float inlier_mm = 30.0f;
  float min_probability = 0.3f;
  bool smooth_probability = true;

  bool enabled() const { return radius_px > 0; }
  // Throws posesynth::Error naming the value out of range.
  void Validate() const;
  // "consensus_radius_px=5 consensus_inlier_mm=30 ...".
  std::string ToString() const;
};

// Filters every object of prediction by consensus (nothing when
// !consensus.enabled()); depth_mm (CV_32FC1, 0 or not finite = no depth) is
// the depth image predicted, which says which pixels have depth. Rows in
// parallel (num_threads, 0 = OpenMP's default). Throws posesynth::Error when
// consensus is invalid or the images' sizes or types differ.
void ApplyNeighbourhoodConsensus(const NeighbourhoodConsensus& consensus,
                                 const cv::Mat& depth_mm, int num_threads,
                                 ForestPrediction* prediction);

}  // namespace posesynth

#pragma once

#include <cstdint>
#include <vector>

#include "posesynth/core/progress_bar.h"
#include "posesynth/core/rng.h"
#include "posesynth/forest/forest_parameters.h"
#include "posesynth/forest/mean_shift.h"
#include "posesynth/forest/pixel_feature.h"
#include "posesynth/forest/training_set.h"

namespace posesynth {

// A split node (leaf < 0: children left, right) or a reference to a leaf.
struct TreeNode {
  PixelPairFeature feature;
  float threshold = 0.0f;
  int32_t left = -1;
  int32_t right = -1;
  int32_t leaf = -1;
};

// What a leaf predicts (Brachmann et al. 2014, Sec. 3.1): p_t(c) for c =
// background (index 0) and each object (1 + k), the share of the leaf's
// training pixel weight (TrainingPixel::weight) of class c, and per object k
// the largest mean-shift mode of its samples' coordinates (support 0 = the
// leaf holds no sample of object k, no mode). A leaf's samples are the
// structure pixels that made it and the leaf pixels that reach it
// (TrainingSet::leaf_pixels).
struct TreeLeaf {
  std::vector<float> class_probability;
  std::vector<CoordinateMode> modes;
};

// What training one tree produced, for the statistics of a run.
struct TreeStatistics {
  int num_nodes = 0;
  int num_leaves = 0;
  int max_leaf_depth = 0;
  double mean_leaf_depth = 0.0;  // weighted by training pixels
};

// One tree of the joint classification-regression forest (Brachmann et al.
// 2014, Sec. 3.1). Trained depth-first on index ranges of the training
// pixels: at each node features_per_node random pixel-pair features with
// thresholds_per_feature thresholds each are evaluated over the node's
// pixels only, and the one maximising the information gain of the joint
// labels (background, or object x grid cell),
//   G = H(S) - |S_l|/|S| H(S_l) - |S_r|/|S| H(S_r),  H = -sum_c p_c log p_c,
// is kept, subject to both children having min_samples_per_node pixels.
// Responses are held for a block of features at a time: at most 2^24 of
// them (64 MB), or one feature's for a node of more pixels than that.
class DecisionTree {
 public:
  DecisionTree() = default;
  // A tree from its parts (when loading); throws posesynth::Error when a
  // child or leaf index is out of range, the tree is not a tree rooted at
  // node 0, or a leaf has the wrong number of classes or modes.
  DecisionTree(std::vector<TreeNode> nodes, std::vector<TreeLeaf> leaves,
               int num_objects);

  // Trains on training_set (validated by the caller). The node at position
  // i of the depth-first order draws its features from rng.Fork(i), and
  // candidate features are evaluated in parallel (num_threads, 0 = OpenMP's
  // default) but reduced in a fixed order, so the tree depends on the seed
  // only, never on the number of threads. progress (may be null) advances by
  // the pixels of each leaf as its growth ends.
  static DecisionTree Train(const TrainingSet& training_set,
                            const ForestParameters& parameters, const Rng& rng,
                            int num_threads, ProgressBar* progress,
                            TreeStatistics* statistics);

  // The leaf that pixel (x, y) with depth depth_mm > 0 reaches.
  int FindLeaf(const FeatureImage& image, int x, int y, float depth_mm) const;

  const std::vector<TreeNode>& nodes() const { return nodes_; }
  const std::vector<TreeLeaf>& leaves() const { return leaves_; }
  int num_objects() const { return num_objects_; }

 private:
  std::vector<TreeNode> nodes_;
  std::vector<TreeLeaf> leaves_;
  int num_objects_ = 0;
};

}  // namespace posesynth

#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "posesynth/forest/decision_tree.h"
#include "posesynth/forest/forest_parameters.h"
#include "posesynth/forest/forest_prediction.h"
#include "posesynth/forest/neighbourhood_consensus.h"
#include "posesynth/forest/training_set.h"

namespace posesynth {

// What training a forest produced: sizes, class counts and time.
struct ForestTrainingStatistics {
  int64_t num_pixels = 0;       // the structure's (TrainingSet::pixels)
  int64_t num_leaf_pixels = 0;  // counted by the leaves only
  int num_images = 0;
  std::vector<int64_t> class_counts;  // [0] background, [1 + k] object k
  std::vector<TreeStatistics> trees;
  double seconds = 0.0;
};

// The joint classification-regression random forest of Brachmann et al.
// 2014 (ECCV), Sec. 3.1, as used by Krull et al. 2015, Sec. 2.1: every tree
// sends a pixel of an RGB-D image to a leaf holding p_t(c) over background
// and the objects, and per object the largest mode of the object
// coordinates. The trees are combined as in Brachmann et al. 2014, Eq. 1:
//   p(c | pixel) = prod_t p_t(c) / sum_{c' in objects + background}
//   prod_t p_t(c'),
// with p(c) = 0 where the trees disagree completely (denominator 0). Pixels
// without depth get probability 0 and no coordinates (NaN).
class Forest {
 public:
  Forest() = default;

  // Trains parameters.num_trees trees one after the other, tree t from
  // Rng(seed).Fork(t), all on the whole training set (the trees differ by
  // their random features). num_threads 0 = OpenMP's default. The result
  // depends on the seed only, not on num_threads. Shows a ProgressBar when
  // show_progress. Throws posesynth::Error on invalid parameters or set.
  static Forest Train(const TrainingSet& training_set,
                      const ForestParameters& parameters, uint64_t seed,
                      int num_threads = 0, bool show_progress = true);

  // Per object of objects(), the combined probability and, per tree, the
  // tree's probability and the object coordinates of its leaf's mode. The
  // features probe the images filtered by parameters().probe_smoothing, and
  // the prediction is filtered by neighbourhood_consensus() when it is
  // enabled. Rows are processed in parallel (num_threads, 0 = OpenMP's
  // default). Throws posesynth::Error when the images are of the wrong type or
  // size.
  ForestPrediction Predict(const cv::Mat& bgr, const cv::Mat& depth_mm,
                           int num_threads = 0) const;

  // Binary file: magic "PSFOREST", format version, a header with the
  // objects (id, box), the parameters, the training seed and the number of
  // training pixels, the trees, and an FNV-1a 64-bit checksum of everything
  // before it, all after the version zlib-compressed from version 3 on.
  // Save creates missing parent directories, writes a temporary file beside
  // `path` and renames it, so that `path` is whole or untouched, and throws
  // when the file cannot be written; Load throws
  // posesynth::Error naming the file when it is missing, foreign, of
  // another version, truncated, corrupt or inconsistent.
  void Save(const std::string& path) const;
  static Forest Load(const std::string& path);

  const std::vector<ForestObject>& objects() const { return objects_; }
  const ForestParameters& parameters() const { return parameters_; }
  // A setting of prediction, not of training: off after Train and Load.
  // Throws posesynth::Error when consensus is invalid.
  void set_neighbourhood_consensus(const NeighbourhoodConsensus& consensus);
  const NeighbourhoodConsensus& neighbourhood_consensus() const {
    return neighbourhood_consensus_;
  }
  uint64_t seed() const { return seed_; }
  int64_t num_training_pixels() const { return num_training_pixels_; }
  const std::vector<DecisionTree>& trees() const { return trees_; }
  // Filled by Train; empty after Load.
  const ForestTrainingStatistics& training_statistics() const {
    return statistics_;
  }

 private:
  std::vector<ForestObject> objects_;
  ForestParameters parameters_;
  uint64_t seed_ = 0;
  int64_t num_training_pixels_ = 0;
  std::vector<DecisionTree> trees_;
  ForestTrainingStatistics statistics_;
  NeighbourhoodConsensus neighbourhood_consensus_;
};

// The version Forest::Save writes: version 2 compressed with zlib (about a
// third of the size). Forest::Load also reads version 2 and version 1,
// which predates ProbeSmoothing: its forests probe unfiltered images.
inline constexpr uint32_t kForestFileVersion = 3;

}  // namespace posesynth

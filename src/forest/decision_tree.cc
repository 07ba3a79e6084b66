#include "posesynth/forest/decision_tree.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// Sum over classes of c log c, for H(S) = log n - (1/n) sum_c n_c log n_c.
double SumCLogC(const int* counts, int num_labels) {
  double sum = 0.0;
  for (int i = 0; i < num_labels; ++i) {
    if (counts[i] > 1)
      sum += counts[i] * std::log(static_cast<double>(counts[i]));
  }
  return sum;
}

// n H(S) = n log n - sum_c n_c log n_c.
double ScaledEntropy(double n, double sum_c_log_c) {
  return n > 0.0 ? n * std::log(n) - sum_c_log_c : 0.0;
}

// The leaf index that pixel (x, y) with depth depth_mm > 0 reaches in the
// tree of nodes (node 0 the root).
int LeafOf(const std::vector<TreeNode>& nodes, const FeatureImage& image, int x,
           int y, float depth_mm) {
  int index = 0;
  while (nodes[index].leaf < 0) {
    const TreeNode& node = nodes[index];
    index = node.feature.Response(image, x, y, depth_mm) < node.threshold
                ? node.left
                : node.right;
  }
  return nodes[index].leaf;
}

struct SplitCandidate {
  double gain = -std::numeric_limits<double>::infinity();
  float threshold = 0.0f;
};

// The best threshold of one feature at a node: the thresholds are the
// responses of the node's pixels at threshold_samples, and the gain G of
// each is computed from a histogram of responses over the sorted thresholds
// (bucket b holds the pixels with b thresholds <= response; such a pixel
// goes left, response < t_j, exactly for the thresholds j >= b). Holds the
// scratch memory of one thread.
class SplitScorer {
 public:
  SplitScorer(const std::vector<int>& local_labels,
              const std::vector<int>& parent_counts, double parent_entropy,
              int min_samples, int num_thresholds)
      : local_(local_labels),
        parent_counts_(parent_counts),
        parent_entropy_(parent_entropy),
        min_samples_(min_samples),
        thresholds_(num_thresholds),
        left_counts_(parent_counts.size()) {}

  SplitCandidate Best(const float* responses, const int* threshold_samples) {
    const int n = static_cast<int>(local_.size());
    const int num_local = static_cast<int>(parent_counts_.size());
    const int num_thresholds = static_cast<int>(thresholds_.size());
    for (int k = 0; k < num_thresholds; ++k) {
      thresholds_[k] = responses[threshold_samples[k]];
    }
    std::sort(thresholds_.begin(), thresholds_.end());
    const int num_unique =
        static_cast<int>(std::unique(thresholds_.begin(), thresholds_.end()) -
                         thresholds_.begin());
    histogram_.assign(static_cast<size_t>(num_unique + 1) * num_local, 0);
    bucket_sizes_.assign(num_unique + 1, 0);
    // A pixel's bucket counts the thresholds t_j <= response, one
    // comparison per threshold over a chunk of pixels at a time: branch-free
    // and vectorised, where a binary search mispredicts at every level.
    constexpr int kChunk = 256;
    int buckets[kChunk];
    for (int start = 0; start < n; start += kChunk) {
      const int count = std::min(kChunk, n - start);
      const float* chunk = responses + start;
      std::fill(buckets, buckets + count, 0);
      for (int j = 0; j < num_unique; ++j) {
        const float threshold = thresholds_[j];
        for (int i = 0; i < count; ++i) buckets[i] += chunk[i] >= threshold;
      }
      const int* labels = &local_[start];
      for (int i = 0; i < count; ++i) {
        ++histogram_[buckets[i] * num_local + labels[i]];
        ++bucket_sizes_[buckets[i]];
      }
    }
    std::fill(left_counts_.begin(), left_counts_.end(), 0);
    int num_left = 0;
    SplitCandidate best;
    for (int j = 0; j < num_unique; ++j) {
      const int* bucket = &histogram_[j * num_local];
      for (int c = 0; c < num_local; ++c) left_counts_[c] += bucket[c];
      num_left += bucket_sizes_[j];
      const int num_right = n - num_left;
      if (num_left < min_samples_ || num_right < min_samples_) continue;
      double left_sum = 0.0, right_sum = 0.0;
      for (int c = 0; c < num_local; ++c) {
        const int l = left_counts_[c];
        const int r = parent_counts_[c] - l;
        if (l > 1) left_sum += l * std::log(static_cast<double>(l));
        if (r > 1) right_sum += r * std::log(static_cast<double>(r));
      }
      const double gain = (parent_entropy_ - ScaledEntropy(num_left, left_sum) -
                           ScaledEntropy(num_right, right_sum)) /
                          n;
      if (gain > best.gain) {
        best.gain = gain;
        best.threshold = thresholds_[j];
      }
    }
    return best;
  }

 private:
  const std::vector<int>& local_;
  const std::vector<int>& parent_counts_;
  const double parent_entropy_;
  const int min_samples_;
  std::vector<float> thresholds_;
  std::vector<int> left_counts_;
  std::vector<int> histogram_;
  std::vector<int> bucket_sizes_;
};

class TreeBuilder {
 public:
  TreeBuilder(const TrainingSet& training_set,
              const ForestParameters& parameters, const Rng& rng,
              int num_threads, ProgressBar* progress)
      : set_(training_set),
        parameters_(parameters),
        rng_(rng),
        num_threads_(num_threads > 0 ? num_threads : omp_get_max_threads()),
        progress_(progress),
        num_classes_(static_cast<int>(training_set.objects.size()) + 1) {
    const int n = static_cast<int>(set_.pixels.size());
    labels_.resize(n);
    order_.resize(n);
    int max_label = 0;
    for (int i = 0; i < n; ++i) {
      labels_[i] =
          JointLabel(set_.pixels[i], set_.objects, parameters_.cells_per_axis);
      max_label = std::max(max_label, labels_[i]);
      order_[i] = i;
    }
    local_label_.assign(max_label + 1, -1);
  }

  void Build(std::vector<TreeNode>* nodes, std::vector<TreeLeaf>* leaves,
             TreeStatistics* statistics) {
    nodes_.clear();
    leaf_ranges_.clear();
    if (!order_.empty()) BuildNode(0, static_cast<int>(order_.size()), 0);
    const std::vector<std::vector<int>> leaf_only = RouteLeafPixels();
    leaves->assign(leaf_ranges_.size(), TreeLeaf());
    // Leaves are independent: their mean-shift runs in parallel.
#pragma omp parallel for schedule(dynamic) num_threads(num_threads_)
    for (int i = 0; i < static_cast<int>(leaf_ranges_.size()); ++i) {
      (*leaves)[i] = MakeLeaf(leaf_ranges_[i].begin, leaf_ranges_[i].end,
                              leaf_only.empty() ? nullptr : &leaf_only[i]);
    }
    *nodes = std::move(nodes_);
    if (statistics != nullptr) {
      statistics->num_nodes = static_cast<int>(nodes->size());
      statistics->num_leaves = static_cast<int>(leaves->size());
      double weighted = 0.0;
      int64_t total = 0;
      statistics->max_leaf_depth = 0;
      for (const LeafRange& range : leaf_ranges_) {
        statistics->max_leaf_depth =
            std::max(statistics->max_leaf_depth, range.depth);
        weighted +=
            static_cast<double>(range.depth) * (range.end - range.begin);
        total += range.end - range.begin;
      }
      statistics->mean_leaf_depth = total > 0 ? weighted / total : 0.0;
    }
  }

 private:
  struct LeafRange {
    int begin, end, depth;
  };

  float Response(const PixelPairFeature& feature, int pixel_index) const {
    const TrainingPixel& pixel = set_.pixels[pixel_index];
    const FeatureImage& image = set_.images[pixel.image];
    return feature.Response(image, pixel.x, pixel.y,
                            image.DepthMm(pixel.x, pixel.y));
  }

  // The best threshold and gain of every feature at the node of the n =
  // local.size() pixels order_[begin, begin + n).
  std::vector<SplitCandidate> ScoreFeatures(
      int begin, const std::vector<PixelPairFeature>& features,
      const std::vector<int>& threshold_samples, const std::vector<int>& local,
      const std::vector<int>& parent_counts, double parent_entropy) const {
    const int n = static_cast<int>(local.size());
    const int num_features = static_cast<int>(features.size());
    const int num_thresholds = parameters_.thresholds_per_feature;
    const int min_samples = parameters_.min_samples_per_node;
    // Responses are computed for a block of features at a time, pixel-major
    // in tiles of kTilePixels: the probes of all the block's features around
    // one pixel fall in the same few kB of its image, which stay in cache,
    // where feature-major order would stream every image through the cache
    // once per feature. A block holds at most kMaxBlockResponses responses
    // (or one feature's, when the node has more pixels).
    constexpr int kTilePixels = 64;
    constexpr int64_t kMaxBlockResponses = int64_t{1} << 24;  // 64 MB
    const int block = static_cast<int>(std::clamp<int64_t>(
        kMaxBlockResponses / n, 1, static_cast<int64_t>(num_features)));
    std::vector<float> responses(static_cast<size_t>(block) * n);
    std::vector<SplitCandidate> candidates(num_features);
    const bool parallel =
        static_cast<int64_t>(n) * num_features > 20000 && num_threads_ > 1;
    for (int first = 0; first < num_features; first += block) {
      const int count = std::min(block, num_features - first);
#pragma omp parallel num_threads(num_threads_) if (parallel)
      {
#pragma omp for schedule(static)
        for (int tile = 0; tile < n; tile += kTilePixels) {
          const int tile_end = std::min(n, tile + kTilePixels);
          for (int k = 0; k < count; ++k) {
            float* feature_responses = &responses[static_cast<size_t>(k) * n];
            for (int i = tile; i < tile_end; ++i) {
              feature_responses[i] =
                  Response(features[first + k], order_[begin + i]);
            }
          }
        }
        SplitScorer scorer(local, parent_counts, parent_entropy, min_samples,
                           num_thresholds);
#pragma omp for schedule(dynamic, 4)
        for (int k = 0; k < count; ++k) {
          const int f = first + k;
          candidates[f] = scorer.Best(&responses[static_cast<size_t>(k) * n],
                                      &threshold_samples[f * num_thresholds]);
        }
      }
    }
    return candidates;
  }

  int BuildNode(int begin, int end, int depth) {
    const int node_id = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    const int n = end - begin;
    const int min_samples = parameters_.min_samples_per_node;

    // The node's labels, renumbered 0..num_local-1 in order of appearance.
    std::vector<int> local(n);
    std::vector<int> present;
    for (int i = 0; i < n; ++i) {
      const int label = labels_[order_[begin + i]];
      if (local_label_[label] < 0) {
        local_label_[label] = static_cast<int>(present.size());
        present.push_back(label);
      }
      local[i] = local_label_[label];
    }
    for (int label : present) local_label_[label] = -1;
    const int num_local = static_cast<int>(present.size());

    if (depth >= parameters_.max_depth || n < 2 * min_samples ||
        num_local <= 1) {
      return MakeLeafNode(node_id, begin, end, depth);
    }

    Rng rng = rng_.Fork(static_cast<uint64_t>(node_id));
    const int num_features = parameters_.features_per_node;
    const int num_thresholds = parameters_.thresholds_per_feature;
    std::vector<PixelPairFeature> features(num_features);
    std::vector<int> threshold_samples(static_cast<size_t>(num_features) *
                                       num_thresholds);
    for (int f = 0; f < num_features; ++f) {
      features[f] = PixelPairFeature::Random(parameters_.max_offset_pxm, &rng);
      for (int k = 0; k < num_thresholds; ++k) {
        threshold_samples[f * num_thresholds + k] = rng.UniformInt(0, n - 1);
      }
    }

    std::vector<int> parent_counts(num_local, 0);
    for (int i = 0; i < n; ++i) ++parent_counts[local[i]];
    const double parent_entropy =
        ScaledEntropy(n, SumCLogC(parent_counts.data(), num_local));

    const std::vector<SplitCandidate> candidates =
        ScoreFeatures(begin, features, threshold_samples, local, parent_counts,
                      parent_entropy);

    int best_feature = -1;
    for (int f = 0; f < num_features; ++f) {
      if (candidates[f].gain > 1e-12 &&
          (best_feature < 0 ||
           candidates[f].gain > candidates[best_feature].gain)) {
        best_feature = f;
      }
    }
    if (best_feature < 0) return MakeLeafNode(node_id, begin, end, depth);

    const PixelPairFeature feature = features[best_feature];
    const float threshold = candidates[best_feature].threshold;
    const int middle = static_cast<int>(
        std::stable_partition(order_.begin() + begin, order_.begin() + end,
                              [&](int pixel_index) {
                                return Response(feature, pixel_index) <
                                       threshold;
                              }) -
        order_.begin());
    nodes_[node_id].feature = feature;
    nodes_[node_id].threshold = threshold;
    const int left = BuildNode(begin, middle, depth + 1);
    const int right = BuildNode(middle, end, depth + 1);
    nodes_[node_id].left = left;
    nodes_[node_id].right = right;
    return node_id;
  }

  // Ends the growth of node_id: its pixels have reached their leaf, which is
  // what the progress bar counts: depth first, leaves finish throughout the
  // learning of the structure (their mean-shift follows it, uncounted).
  int MakeLeafNode(int node_id, int begin, int end, int depth) {
    nodes_[node_id].leaf = static_cast<int>(leaf_ranges_.size());
    leaf_ranges_.push_back({begin, end, depth});
    if (progress_ != nullptr) progress_->Advance(end - begin);
    return node_id;
  }

  // The leaf pixels (TrainingSet::leaf_pixels) that reach each leaf, in the
  // order of the set; empty when the set has none.
  std::vector<std::vector<int>> RouteLeafPixels() const {
    const int n = static_cast<int>(set_.leaf_pixels.size());
    if (n == 0) return {};
    std::vector<int> leaf_of(n);
#pragma omp parallel for schedule(static) num_threads(num_threads_)
    for (int i = 0; i < n; ++i) {
      const TrainingPixel& pixel = set_.leaf_pixels[i];
      const FeatureImage& image = set_.images[pixel.image];
      leaf_of[i] = LeafOf(nodes_, image, pixel.x, pixel.y,
                          image.DepthMm(pixel.x, pixel.y));
    }
    std::vector<std::vector<int>> reaching(leaf_ranges_.size());
    for (int i = 0; i < n; ++i) reaching[leaf_of[i]].push_back(i);
    return reaching;
  }

  // A leaf from the structure pixels order_[begin, end) that made it and the
  // leaf pixels leaf_only (may be null) that reach it.
  TreeLeaf MakeLeaf(int begin, int end,
                    const std::vector<int>* leaf_only) const {
    TreeLeaf leaf;
    const int num_objects = num_classes_ - 1;
    leaf.class_probability.assign(num_classes_, 0.0f);
    std::vector<std::vector<Eigen::Vector3f>> coordinates(num_objects);
    // p_t(c) = sum of the weights of class c / sum of all weights.
    std::vector<double> class_weight(num_classes_, 0.0);
    double total_weight = 0.0;
    const auto count = [&](const TrainingPixel& pixel) {
      class_weight[pixel.object + 1] += pixel.weight;
      total_weight += pixel.weight;
      if (pixel.object >= 0) {
        coordinates[pixel.object].emplace_back(pixel.coordinates_mm[0],
                                               pixel.coordinates_mm[1],
                                               pixel.coordinates_mm[2]);
      }
    };
    for (int i = begin; i < end; ++i) count(set_.pixels[order_[i]]);
    if (leaf_only != nullptr) {
      for (int i : *leaf_only) count(set_.leaf_pixels[i]);
    }
    for (int c = 0; c < num_classes_; ++c) {
      leaf.class_probability[c] =
          static_cast<float>(class_weight[c] / total_weight);
    }
    leaf.modes.resize(num_objects);
    constexpr size_t kMaxModePoints = 500;
    for (int k = 0; k < num_objects; ++k) {
      std::vector<Eigen::Vector3f>& points = coordinates[k];
      if (points.empty()) continue;
      if (points.size() > kMaxModePoints) {
        std::vector<Eigen::Vector3f> subset(kMaxModePoints);
        for (size_t i = 0; i < kMaxModePoints; ++i) {
          subset[i] = points[i * points.size() / kMaxModePoints];
        }
        points.swap(subset);
      }
      leaf.modes[k] =
          FindLargestMode(points, parameters_.mean_shift_bandwidth_mm);
    }
    return leaf;
  }

  const TrainingSet& set_;
  const ForestParameters& parameters_;
  const Rng& rng_;
  const int num_threads_;
  ProgressBar* progress_;
  const int num_classes_;
  std::vector<int> labels_;
  std::vector<int> order_;
  std::vector<int> local_label_;
  std::vector<TreeNode> nodes_;
  std::vector<LeafRange> leaf_ranges_;
};

}  // namespace

DecisionTree::DecisionTree(std::vector<TreeNode> nodes,
                           std::vector<TreeLeaf> leaves, int num_objects)
    : nodes_(std::move(nodes)),
      leaves_(std::move(leaves)),
      num_objects_(num_objects) {
  const int num_nodes = static_cast<int>(nodes_.size());
  const int num_leaves = static_cast<int>(leaves_.size());
  if (num_nodes == 0) throw Error("forest tree: no nodes");
  // Every node but the root must be the child of exactly one node, and
  // children come after their parent (depth-first order), so there is no
  // cycle and node 0 is the root.
  std::vector<int> parents(num_nodes, 0);
  std::vector<int> leaf_uses(num_leaves, 0);
  for (int i = 0; i < num_nodes; ++i) {
    const TreeNode& node = nodes_[i];
    if (node.leaf >= 0) {
      if (node.leaf >= num_leaves) {
        throw Error("forest tree: node " + std::to_string(i) + " names leaf " +
                    std::to_string(node.leaf) + " of " +
                    std::to_string(num_leaves));
      }
      ++leaf_uses[node.leaf];
      continue;
    }
    for (int child : {node.left, node.right}) {
      if (child <= i || child >= num_nodes) {
        throw Error("forest tree: node " + std::to_string(i) +
                    " has child index " + std::to_string(child) + " of " +
                    std::to_string(num_nodes));
      }
      ++parents[child];
    }
    if (node.feature.type != PixelPairFeature::Type::kDepth &&
        node.feature.type != PixelPairFeature::Type::kColor) {
      throw Error("forest tree: node " + std::to_string(i) +
                  " has an unknown feature type");
    }
    if (node.feature.channel1 > 2 || node.feature.channel2 > 2) {
      throw Error("forest tree: node " + std::to_string(i) +
                  " reads a colour channel > 2");
    }
  }
  for (int i = 1; i < num_nodes; ++i) {
    if (parents[i] != 1) {
      throw Error("forest tree: node " + std::to_string(i) + " has " +
                  std::to_string(parents[i]) + " parents");
    }
  }
  for (int i = 0; i < num_leaves; ++i) {
    if (leaf_uses[i] != 1) {
      throw Error("forest tree: leaf " + std::to_string(i) + " is used " +
                  std::to_string(leaf_uses[i]) + " times");
    }
    if (static_cast<int>(leaves_[i].class_probability.size()) !=
            num_objects + 1 ||
        static_cast<int>(leaves_[i].modes.size()) != num_objects) {
      throw Error("forest tree: leaf " + std::to_string(i) +
                  " has the wrong number of classes or modes");
    }
  }
}

DecisionTree DecisionTree::Train(const TrainingSet& training_set,
                                 const ForestParameters& parameters,
                                 const Rng& rng, int num_threads,
                                 ProgressBar* progress,
                                 TreeStatistics* statistics) {
  if (training_set.pixels.empty()) {
    throw Error("forest training: the training set has no pixels");
  }
  TreeBuilder builder(training_set, parameters, rng, num_threads, progress);
  DecisionTree tree;
  tree.num_objects_ = static_cast<int>(training_set.objects.size());
  builder.Build(&tree.nodes_, &tree.leaves_, statistics);
  return tree;
}

int DecisionTree::FindLeaf(const FeatureImage& image, int x, int y,
                           float depth_mm) const {
  return LeafOf(nodes_, image, x, y, depth_mm);
}

}  // namespace posesynth

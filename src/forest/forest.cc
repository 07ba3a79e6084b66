#include "posesynth/forest/forest.h"

#include <omp.h>
#include <zlib.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"

namespace posesynth {
namespace {

constexpr char kMagic[8] = {'P', 'S', 'F', 'O', 'R', 'E', 'S', 'T'};

uint64_t Fnv1a64(const char* data, size_t size) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < size; ++i) {
    hash ^= static_cast<uint8_t>(data[i]);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// Appends plain values in the machine's byte order (little-endian on every
// supported platform).
class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    const char* bytes = reinterpret_cast<const char*>(&value);
    buffer_.append(bytes, sizeof(T));
  }
  std::string& buffer() { return buffer_; }

 private:
  std::string buffer_;
};

// Reads what Writer wrote, throwing when the data ends early.
class Reader {
 public:
  Reader(const std::string& path, const char* data, size_t size)
      : path_(path), data_(data), size_(size) {}
  template <typename T>
  T Get(const char* what) {
    if (size_ - position_ < sizeof(T)) {
      throw Error(path_ + ": forest file is truncated (reading " + what + ")");
    }
    T value;
    std::memcpy(&value, data_ + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  // A count that must lie in [0, max].
  int64_t Count(const char* what, int64_t max) {
    const int64_t value = Get<int64_t>(what);
    if (value < 0 || value > max) {
      throw Error(path_ + ": forest file has an invalid " + what + " (" +
                  std::to_string(value) + ")");
    }
    return value;
  }
  bool AtEnd() const { return position_ == size_; }

 private:
  const std::string& path_;
  const char* data_;
  size_t size_;
  size_t position_ = 0;
};

void PutParameters(const ForestParameters& p, Writer* w) {
  w->Put<int32_t>(p.num_trees);
  w->Put<int32_t>(p.max_depth);
  w->Put<int32_t>(p.min_samples_per_node);
  w->Put<int32_t>(p.features_per_node);
  w->Put<int32_t>(p.thresholds_per_feature);
  w->Put<double>(p.max_offset_pxm);
  w->Put<int32_t>(p.cells_per_axis);
  w->Put<double>(p.mean_shift_bandwidth_mm);
  w->Put<double>(p.probe_smoothing.color_sigma_px);
  w->Put<int32_t>(p.probe_smoothing.depth_median_px);
}

// Version 3 stores what follows the magic and the version zlib-compressed,
// after its uncompressed size (uint64):
//   "PSFOREST" | version | size | deflate(objects ... trees | checksum).
// The checksum is that of the uncompressed file, as in versions 1 and 2.
constexpr size_t kHeaderSize = sizeof(kMagic) + sizeof(uint32_t);

std::string Compressed(const std::string& uncompressed) {
  const char* body = uncompressed.data() + kHeaderSize;
  const uint64_t body_size = uncompressed.size() - kHeaderSize;
  uLongf size = compressBound(body_size);
  std::string out(kHeaderSize + sizeof(uint64_t) + size, '\0');
  std::memcpy(out.data(), uncompressed.data(), kHeaderSize);
  std::memcpy(out.data() + kHeaderSize, &body_size, sizeof(body_size));
  char* compressed = out.data() + kHeaderSize + sizeof(uint64_t);
  if (compress2(reinterpret_cast<Bytef*>(compressed), &size,
                reinterpret_cast<const Bytef*>(body), body_size,
                Z_DEFAULT_COMPRESSION) != Z_OK) {
    throw Error("forest file: zlib compression failed");
  }
  out.resize(kHeaderSize + sizeof(uint64_t) + size);
  return out;
}

// The file as versions 1 and 2 lay it out: data itself for them, the
// uncompressed body after the header for version 3. Anything else is
// returned unchanged for Load to reject.
std::string Decompressed(const std::string& path, const std::string& data) {
  if (data.size() < kHeaderSize + sizeof(uint64_t) ||
      std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    return data;
  }
  uint32_t version;
  std::memcpy(&version, data.data() + sizeof(kMagic), sizeof(version));
  if (version < 3) return data;
  uint64_t body_size;
  std::memcpy(&body_size, data.data() + kHeaderSize, sizeof(body_size));
  // deflate compresses at most about 1032:1.
  const size_t compressed_size = data.size() - kHeaderSize - sizeof(uint64_t);
  if (body_size > 1100 * static_cast<uint64_t>(compressed_size) + 64) {
    throw Error(path + ": forest file is corrupt (impossible size " +
                std::to_string(body_size) + ")");
  }
  std::string out(kHeaderSize + body_size, '\0');
  std::memcpy(out.data(), data.data(), kHeaderSize);
  uLongf size = body_size;
  const int status =
      uncompress(reinterpret_cast<Bytef*>(out.data() + kHeaderSize), &size,
                 reinterpret_cast<const Bytef*>(data.data() + kHeaderSize +
                                                sizeof(uint64_t)),
                 compressed_size);
  if (status != Z_OK || size != body_size) {
    throw Error(path + ": forest file is truncated or corrupt (zlib: " +
                std::to_string(status) + ")");
  }
  return out;
}

ForestParameters GetParameters(uint32_t version, Reader* r) {
  ForestParameters p;
  p.num_trees = r->Get<int32_t>("num_trees");
  p.max_depth = r->Get<int32_t>("max_depth");
  p.min_samples_per_node = r->Get<int32_t>("min_samples_per_node");
  p.features_per_node = r->Get<int32_t>("features_per_node");
  p.thresholds_per_feature = r->Get<int32_t>("thresholds_per_feature");
  p.max_offset_pxm = r->Get<double>("max_offset_pxm");
  p.cells_per_axis = r->Get<int32_t>("cells_per_axis");
  p.mean_shift_bandwidth_mm = r->Get<double>("mean_shift_bandwidth_mm");
  if (version >= 2) {
    p.probe_smoothing.color_sigma_px = r->Get<double>("probe_color_sigma_px");
    p.probe_smoothing.depth_median_px =
        r->Get<int32_t>("probe_depth_median_px");
  }
  return p;
}

}  // namespace

Forest Forest::Train(const TrainingSet& training_set,
                     const ForestParameters& parameters, uint64_t seed,
                     int num_threads, bool show_progress) {
  parameters.Validate();
  training_set.Validate();
  for (const FeatureImage& image : training_set.images) {
    if (image.smoothing() != parameters.probe_smoothing) {
      throw Error("forest training: the training images were filtered with " +
                  image.smoothing().ToString() + ", the parameters ask for " +
                  parameters.probe_smoothing.ToString());
    }
  }
  if (training_set.objects.empty()) {
    throw Error("forest training: the training set has no objects");
  }
  const auto start = std::chrono::steady_clock::now();
  Forest forest;
  forest.objects_ = training_set.objects;
  forest.parameters_ = parameters;
  forest.seed_ = seed;
  forest.num_training_pixels_ =
      static_cast<int64_t>(training_set.pixels.size());
  forest.statistics_.num_pixels = forest.num_training_pixels_;
  forest.statistics_.num_leaf_pixels =
      static_cast<int64_t>(training_set.leaf_pixels.size());
  forest.statistics_.num_images = static_cast<int>(training_set.images.size());
  forest.statistics_.class_counts = training_set.ClassCounts();

  std::unique_ptr<ProgressBar> progress;
  if (show_progress) {
    progress = std::make_unique<ProgressBar>(
        forest.num_training_pixels_ * parameters.num_trees,
        "training forest (" + std::to_string(parameters.num_trees) + " trees)",
        "px");
  }
  const Rng rng(seed);
  for (int t = 0; t < parameters.num_trees; ++t) {
    TreeStatistics statistics;
    forest.trees_.push_back(DecisionTree::Train(training_set, parameters,
                                                rng.Fork(t), num_threads,
                                                progress.get(), &statistics));
    forest.statistics_.trees.push_back(statistics);
  }
  progress.reset();
  forest.statistics_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return forest;
}

ForestPrediction Forest::Predict(const cv::Mat& bgr, const cv::Mat& depth_mm,
                                 int num_threads) const {
  if (trees_.empty()) throw Error("forest prediction: the forest is empty");
  const FeatureImage image(bgr, depth_mm, parameters_.probe_smoothing);
  const int width = image.width();
  const int height = image.height();
  const int num_trees = static_cast<int>(trees_.size());
  const int num_objects = static_cast<int>(objects_.size());
  const int num_classes = num_objects + 1;
  const float nan = std::numeric_limits<float>::quiet_NaN();

  ForestPrediction prediction;
  prediction.objects.resize(num_objects);
  for (int k = 0; k < num_objects; ++k) {
    ObjectPrediction& object = prediction.objects[k];
    object.obj_id = objects_[k].obj_id;
    object.probability = cv::Mat::zeros(height, width, CV_32FC1);
    for (int t = 0; t < num_trees; ++t) {
      object.tree_probability.push_back(
          cv::Mat::zeros(height, width, CV_32FC1));
      object.tree_coordinates_mm.push_back(
          cv::Mat(height, width, CV_32FC3, cv::Scalar(nan, nan, nan)));
    }
  }

  const int threads = num_threads > 0 ? num_threads : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
  {
    std::vector<const TreeLeaf*> leaves(num_trees);
    std::vector<double> product(num_classes);
#pragma omp for schedule(dynamic, 4)
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        if (!image.HasDepth(x, y)) continue;
        const float depth = image.DepthMm(x, y);
        for (int t = 0; t < num_trees; ++t) {
          leaves[t] =
              &trees_[t].leaves()[trees_[t].FindLeaf(image, x, y, depth)];
        }
        double normaliser = 0.0;
        for (int c = 0; c < num_classes; ++c) {
          double p = 1.0;
          for (int t = 0; t < num_trees; ++t) {
            p *= leaves[t]->class_probability[c];
          }
          product[c] = p;
          normaliser += p;
        }
        for (int k = 0; k < num_objects; ++k) {
          ObjectPrediction& object = prediction.objects[k];
          object.probability.ptr<float>(y)[x] =
              normaliser > 0.0 ? static_cast<float>(product[k + 1] / normaliser)
                               : 0.0f;
          for (int t = 0; t < num_trees; ++t) {
            object.tree_probability[t].ptr<float>(y)[x] =
                leaves[t]->class_probability[k + 1];
            const CoordinateMode& mode = leaves[t]->modes[k];
            if (mode.support > 0) {
              float* coordinates =
                  object.tree_coordinates_mm[t].ptr<float>(y) + 3 * x;
              coordinates[0] = mode.center_mm.x();
              coordinates[1] = mode.center_mm.y();
              coordinates[2] = mode.center_mm.z();
            }
          }
        }
      }
    }
  }
  ApplyNeighbourhoodConsensus(neighbourhood_consensus_, depth_mm, threads,
                              &prediction);
  return prediction;
}

void Forest::set_neighbourhood_consensus(
    const NeighbourhoodConsensus& consensus) {
  consensus.Validate();
  neighbourhood_consensus_ = consensus;
}

void Forest::Save(const std::string& path) const {
  Writer w;
  w.buffer().append(kMagic, sizeof(kMagic));
  w.Put<uint32_t>(kForestFileVersion);
  w.Put<int64_t>(static_cast<int64_t>(objects_.size()));
  for (const ForestObject& object : objects_) {
    w.Put<int32_t>(object.obj_id);
    for (int i = 0; i < 3; ++i) w.Put<float>(object.box_min_mm[i]);
    for (int i = 0; i < 3; ++i) w.Put<float>(object.box_size_mm[i]);
  }
  PutParameters(parameters_, &w);
  w.Put<uint64_t>(seed_);
  w.Put<int64_t>(num_training_pixels_);
  w.Put<int64_t>(static_cast<int64_t>(trees_.size()));
  for (const DecisionTree& tree : trees_) {
    w.Put<int64_t>(static_cast<int64_t>(tree.nodes().size()));
    for (const TreeNode& node : tree.nodes()) {
      w.Put<uint8_t>(static_cast<uint8_t>(node.feature.type));
      w.Put<uint8_t>(node.feature.channel1);
      w.Put<uint8_t>(node.feature.channel2);
      for (int i = 0; i < 2; ++i) w.Put<float>(node.feature.offset1_pxm[i]);
      for (int i = 0; i < 2; ++i) w.Put<float>(node.feature.offset2_pxm[i]);
      w.Put<float>(node.threshold);
      w.Put<int32_t>(node.left);
      w.Put<int32_t>(node.right);
      w.Put<int32_t>(node.leaf);
    }
    w.Put<int64_t>(static_cast<int64_t>(tree.leaves().size()));
    for (const TreeLeaf& leaf : tree.leaves()) {
      for (float p : leaf.class_probability) w.Put<float>(p);
      for (const CoordinateMode& mode : leaf.modes) {
        for (int i = 0; i < 3; ++i) w.Put<float>(mode.center_mm[i]);
        w.Put<float>(mode.spread_mm);
        w.Put<int32_t>(mode.support);
      }
    }
  }
  const uint64_t checksum = Fnv1a64(w.buffer().data(), w.buffer().size());
  w.Put<uint64_t>(checksum);
  const std::string file_data = Compressed(w.buffer());
  WriteFileAtomically(path, file_data);
}

Forest Forest::Load(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot open the forest file");
  const std::string data =
      Decompressed(path, std::string((std::istreambuf_iterator<char>(file)),
                                     std::istreambuf_iterator<char>()));
  if (data.size() < sizeof(kMagic) ||
      std::memcmp(data.data(), kMagic, sizeof(kMagic)) != 0) {
    throw Error(path + ": not a posesynth forest file (no PSFOREST magic)");
  }
  Reader header(path, data.data() + sizeof(kMagic),
                data.size() - sizeof(kMagic));
  const uint32_t version = header.Get<uint32_t>("format version");
  if (version < 1 || version > kForestFileVersion) {
    throw Error(path + ": forest file format version " +
                std::to_string(version) + ", this build reads versions 1 to " +
                std::to_string(kForestFileVersion));
  }
  if (data.size() < sizeof(kMagic) + sizeof(uint32_t) + sizeof(uint64_t)) {
    throw Error(path + ": forest file is truncated (no checksum)");
  }
  const size_t payload_size = data.size() - sizeof(uint64_t);
  uint64_t stored_checksum;
  std::memcpy(&stored_checksum, data.data() + payload_size, sizeof(uint64_t));
  if (Fnv1a64(data.data(), payload_size) != stored_checksum) {
    throw Error(path +
                ": forest file is truncated or corrupt (checksum mismatch)");
  }

  const size_t body_offset = sizeof(kMagic) + sizeof(uint32_t);
  Reader r(path, data.data() + body_offset, payload_size - body_offset);
  Forest forest;
  const int64_t num_objects = r.Count("number of objects", 1 << 16);
  for (int64_t k = 0; k < num_objects; ++k) {
    ForestObject object;
    object.obj_id = r.Get<int32_t>("object id");
    for (int i = 0; i < 3; ++i) object.box_min_mm[i] = r.Get<float>("box");
    for (int i = 0; i < 3; ++i) object.box_size_mm[i] = r.Get<float>("box");
    forest.objects_.push_back(object);
  }
  forest.parameters_ = GetParameters(version, &r);
  try {
    forest.parameters_.Validate();
  } catch (const Error& error) {
    throw Error(path + ": " + error.what());
  }
  forest.seed_ = r.Get<uint64_t>("seed");
  forest.num_training_pixels_ =
      r.Count("number of training pixels", std::numeric_limits<int64_t>::max());
  const int64_t num_trees = r.Count("number of trees", 1 << 16);
  const int64_t max_records = static_cast<int64_t>(data.size());
  for (int64_t t = 0; t < num_trees; ++t) {
    std::vector<TreeNode> nodes(r.Count("number of nodes", max_records));
    for (TreeNode& node : nodes) {
      node.feature.type =
          static_cast<PixelPairFeature::Type>(r.Get<uint8_t>("feature type"));
      node.feature.channel1 = r.Get<uint8_t>("feature channel");
      node.feature.channel2 = r.Get<uint8_t>("feature channel");
      for (int i = 0; i < 2; ++i)
        node.feature.offset1_pxm[i] = r.Get<float>("offset");
      for (int i = 0; i < 2; ++i)
        node.feature.offset2_pxm[i] = r.Get<float>("offset");
      node.threshold = r.Get<float>("threshold");
      node.left = r.Get<int32_t>("child");
      node.right = r.Get<int32_t>("child");
      node.leaf = r.Get<int32_t>("leaf");
    }
    std::vector<TreeLeaf> leaves(r.Count("number of leaves", max_records));
    for (TreeLeaf& leaf : leaves) {
      leaf.class_probability.resize(num_objects + 1);
      for (float& p : leaf.class_probability) p = r.Get<float>("probability");
      leaf.modes.resize(num_objects);
      for (CoordinateMode& mode : leaf.modes) {
        for (int i = 0; i < 3; ++i) mode.center_mm[i] = r.Get<float>("mode");
        mode.spread_mm = r.Get<float>("mode spread");
        mode.support = r.Get<int32_t>("mode support");
      }
    }
    try {
      forest.trees_.emplace_back(std::move(nodes), std::move(leaves),
                                 static_cast<int>(num_objects));
    } catch (const Error& error) {
      throw Error(path + ": tree " + std::to_string(t) + ": " + error.what());
    }
  }
  if (!r.AtEnd()) {
    throw Error(path + ": forest file has trailing data after the trees");
  }
  if (static_cast<int64_t>(forest.trees_.size()) !=
      forest.parameters_.num_trees) {
    throw Error(path + ": forest file holds " + std::to_string(num_trees) +
                " trees, its header says " +
                std::to_string(forest.parameters_.num_trees));
  }
  return forest;
}

}  // namespace posesynth

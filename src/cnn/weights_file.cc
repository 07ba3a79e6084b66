#include "posesynth/cnn/weights_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

constexpr char kMagic[8] = {'P', 'S', 'C', 'N', 'N', 'W', 'T', 'S'};
constexpr char kEndMark[5] = {'P', 'S', 'E', 'N', 'D'};
constexpr uint32_t kVersion = 5;
constexpr uint32_t kFirstVersionWithEncoding = 2;
constexpr uint32_t kFirstVersionWithBrachmannWeight = 3;
constexpr uint32_t kFirstVersionWithGlobalPool = 4;
constexpr uint32_t kFirstVersionWithSupersampling = 5;
constexpr uint32_t kMaxConfigBytes = 1u << 20;

template <typename T>
void Put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T Get(std::istream& in, const std::string& name, const char* what) {
  T value;
  if (!in.read(reinterpret_cast<char*>(&value), sizeof(T))) {
    throw Error(name + ": truncated weights (reading " + what + ")");
  }
  return value;
}

}  // namespace

void ValidateBrachmannWeight(double weight) {
  if (!(weight >= 0.0) || !std::isfinite(weight)) {
    throw Error("brachmann_weight " + std::to_string(weight) +
                " must be finite and >= 0 (0: the paper's energy)");
  }
}

void CnnInputEncoding::Validate() const {
  if (!(depth_clip_diameters >= 0.0) || !std::isfinite(depth_clip_diameters)) {
    throw Error("CnnInputEncoding: depth_clip_diameters " +
                std::to_string(depth_clip_diameters) +
                " must be 0 (millimetres) or a positive clip");
  }
  if (supersampling < 1 || supersampling > kMaxSupersampling) {
    throw Error("CnnInputEncoding: supersampling " +
                std::to_string(supersampling) + " must be in 1.." +
                std::to_string(kMaxSupersampling));
  }
}

std::string CnnInputEncoding::ToString() const {
  const std::string sampling =
      supersampling == 1
          ? ""
          : ", each input pixel the mean of " + std::to_string(supersampling) +
                "x" + std::to_string(supersampling) + " samples";
  if (depth_in_millimetres())
    return "depth channels in mm (the paper)" + sampling;
  return "depth channels in diameters, clipped to +-" +
         std::to_string(depth_clip_diameters) + sampling;
}

void WriteWeights(std::ostream& out, const WeightsBlock& block) {
  const CnnArchitecture& a = block.header.architecture;
  a.Validate();
  block.header.input_encoding.Validate();
  ValidateBrachmannWeight(block.header.brachmann_weight);
  if (static_cast<int64_t>(block.parameters.size()) != a.NumParameters()) {
    throw Error("WriteWeights: " + std::to_string(block.parameters.size()) +
                " values for an architecture of " +
                std::to_string(a.NumParameters()) + " parameters");
  }
  out.write(kMagic, sizeof(kMagic));
  Put(out, kVersion);
  for (int32_t v : {a.input_channels, a.input_size_px, a.conv1, a.conv2,
                    a.conv3, a.conv4, a.fc1, a.fc2}) {
    Put(out, v);
  }
  Put(out, block.header.input_encoding.depth_clip_diameters);
  Put(out, block.header.brachmann_weight);
  Put(out, static_cast<uint32_t>(a.global_pool));
  Put(out, static_cast<uint32_t>(block.header.input_encoding.supersampling));
  Put(out, block.header.seed);
  Put(out, static_cast<uint32_t>(block.header.training_config.size()));
  out.write(block.header.training_config.data(),
            block.header.training_config.size());
  Put(out, static_cast<uint64_t>(block.parameters.size()));
  out.write(reinterpret_cast<const char*>(block.parameters.data()),
            block.parameters.size() * sizeof(float));
  out.write(kEndMark, sizeof(kEndMark));
}

WeightsBlock ReadWeights(std::istream& in, const std::string& name) {
  char magic[sizeof(kMagic)];
  if (!in.read(magic, sizeof(magic)) ||
      std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    throw Error(name + ": not a posesynth CNN weights file (bad magic)");
  }
  const uint32_t version = Get<uint32_t>(in, name, "version");
  if (version < 1 || version > kVersion) {
    throw Error(name + ": weights format version " + std::to_string(version) +
                ", this build reads versions 1 to " + std::to_string(kVersion));
  }
  WeightsBlock block;
  CnnArchitecture& a = block.header.architecture;
  for (int* field : {&a.input_channels, &a.input_size_px, &a.conv1, &a.conv2,
                     &a.conv3, &a.conv4, &a.fc1, &a.fc2}) {
    *field = Get<int32_t>(in, name, "architecture");
  }
  try {
    a.Validate();
  } catch (const Error& error) {
    throw Error(name + ": " + error.what());
  }
  if (version >= kFirstVersionWithEncoding) {
    block.header.input_encoding.depth_clip_diameters =
        Get<double>(in, name, "input encoding");
    try {
      block.header.input_encoding.Validate();
    } catch (const Error& error) {
      throw Error(name + ": " + error.what());
    }
  }
  if (version >= kFirstVersionWithBrachmannWeight) {
    block.header.brachmann_weight = Get<double>(in, name, "brachmann weight");
    try {
      ValidateBrachmannWeight(block.header.brachmann_weight);
    } catch (const Error& error) {
      throw Error(name + ": " + error.what());
    }
  }
  if (version >= kFirstVersionWithGlobalPool) {
    const uint32_t pool = Get<uint32_t>(in, name, "global pool");
    if (pool > static_cast<uint32_t>(GlobalPool::kMean)) {
      throw Error(name + ": global pool " + std::to_string(pool) +
                  " is neither 0 (max) nor 1 (mean)");
    }
    a.global_pool = static_cast<GlobalPool>(pool);
  }
  if (version >= kFirstVersionWithSupersampling) {
    const uint32_t k = Get<uint32_t>(in, name, "supersampling");
    if (k < 1 || k > CnnInputEncoding::kMaxSupersampling) {
      throw Error(name + ": supersampling " + std::to_string(k) +
                  " is not in 1.." +
                  std::to_string(CnnInputEncoding::kMaxSupersampling));
    }
    block.header.input_encoding.supersampling = static_cast<int>(k);
  }
  block.header.seed = Get<uint64_t>(in, name, "seed");
  const uint32_t config_bytes = Get<uint32_t>(in, name, "config length");
  if (config_bytes > kMaxConfigBytes) {
    throw Error(name + ": training config of " + std::to_string(config_bytes) +
                " bytes is implausible");
  }
  block.header.training_config.resize(config_bytes);
  if (!in.read(block.header.training_config.data(), config_bytes)) {
    throw Error(name + ": truncated weights (reading training config)");
  }
  const uint64_t count = Get<uint64_t>(in, name, "parameter count");
  if (count != static_cast<uint64_t>(a.NumParameters())) {
    throw Error(name + ": " + std::to_string(count) +
                " parameters stored, the architecture (" + a.ToString() +
                ") has " + std::to_string(a.NumParameters()));
  }
  // Read in blocks, so that a count the file does not hold (truncated or
  // corrupt) costs no more memory than the file itself.
  constexpr uint64_t kBlockValues = 1u << 20;
  while (block.parameters.size() < count) {
    const size_t begin = block.parameters.size();
    const size_t values = std::min(kBlockValues, count - begin);
    block.parameters.resize(begin + values);
    if (!in.read(reinterpret_cast<char*>(block.parameters.data() + begin),
                 values * sizeof(float))) {
      throw Error(name + ": truncated weights (reading " +
                  std::to_string(count) + " parameters)");
    }
  }
  char end[sizeof(kEndMark)];
  if (!in.read(end, sizeof(end)) ||
      std::memcmp(end, kEndMark, sizeof(kEndMark)) != 0) {
    throw Error(name + ": weights end mark missing (truncated or corrupt)");
  }
  return block;
}

void WriteWeightsFile(const std::string& path, const WeightsBlock& block) {
  std::ostringstream out;
  WriteWeights(out, block);
  WriteFileAtomically(path, out.str());
}

WeightsBlock ReadWeightsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open weights file");
  WeightsBlock block = ReadWeights(in, path);
  if (in.peek() != std::char_traits<char>::eof()) {
    throw Error(path + ": trailing bytes after the weights");
  }
  return block;
}

}  // namespace posesynth

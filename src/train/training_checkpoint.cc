#include "posesynth/train/training_checkpoint.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

constexpr char kMagic[8] = {'P', 'S', 'T', 'R', 'A', 'I', 'N', 'C'};
constexpr char kEndMark[5] = {'P', 'S', 'E', 'N', 'D'};
// Version 2 added the minimum sample energy, validation instances and the
// per-layer diagnostics, 3 the search's truth share, 4 the chain's distances
// from the truth, 5 the average of the iterates.
constexpr uint32_t kVersion = 5;
constexpr uint32_t kMaxLayerValues = 64;
constexpr uint32_t kMaxRows = 1u << 24;
constexpr uint32_t kMaxRngStateBytes = 1u << 16;

template <typename T>
void Put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
T Get(std::istream& in, const std::string& path, const char* what) {
  T value;
  if (!in.read(reinterpret_cast<char*>(&value), sizeof(T))) {
    throw Error(path + ": truncated checkpoint (reading " + what + ")");
  }
  return value;
}

void PutValues(std::ostream& out, const std::vector<double>& values) {
  Put(out, static_cast<uint32_t>(values.size()));
  for (double v : values) Put(out, v);
}

std::vector<double> GetValues(std::istream& in, const std::string& path) {
  const uint32_t count = Get<uint32_t>(in, path, "log diagnostics");
  if (count > kMaxLayerValues) {
    throw Error(path + ": implausible count of per-layer log values");
  }
  std::vector<double> values(count);
  for (double& v : values) v = Get<double>(in, path, "log diagnostics");
  return values;
}

}  // namespace

const std::vector<float>& ResultParameters(const TrainingState& state) {
  if (state.num_averaged > 0) return state.averaged_parameters;
  if (state.best_step >= 0) return state.best_parameters;
  return state.parameters;
}

void WriteCheckpoint(const std::string& path, const TrainingState& state) {
  std::ostringstream out;
  out.write(kMagic, sizeof(kMagic));
  Put(out, kVersion);
  Put(out, static_cast<int32_t>(state.step));
  Put(out, state.best_accuracy);
  Put(out, static_cast<int32_t>(state.best_step));
  Put(out, static_cast<uint32_t>(state.rng_state.size()));
  out.write(state.rng_state.data(), state.rng_state.size());
  Put(out, static_cast<uint32_t>(state.log.size()));
  for (const TrainingLogRow& row : state.log) {
    Put(out, static_cast<int32_t>(row.step));
    for (double v : {row.energy_ground_truth, row.mean_sample_energy,
                     row.min_sample_energy, row.acceptance_rate,
                     row.learning_rate, row.validation_accuracy, row.seconds}) {
      Put(out, v);
    }
    Put(out, static_cast<int32_t>(row.validation_instances));
    Put(out, row.search_truth_share);
    for (double v :
         {row.chain_start_rotation_deg, row.chain_start_translation_mm,
          row.chain_rotation_deg, row.chain_translation_mm}) {
      Put(out, v);
    }
    PutValues(out, row.saturated_share);
    PutValues(out, row.gradient_norm);
    PutValues(out, row.step_norm);
  }
  WriteWeights(out, {state.header, state.parameters});
  WriteWeights(out, {state.header, state.best_parameters});
  Put(out, static_cast<int32_t>(state.num_averaged));
  if (state.num_averaged > 0) {
    WriteWeights(out, {state.header, state.averaged_parameters});
  }
  out.write(kEndMark, sizeof(kEndMark));
  WriteFileAtomically(path, out.str());
}

TrainingState ReadCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open checkpoint");
  char magic[sizeof(kMagic)];
  if (!in.read(magic, sizeof(magic)) ||
      std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    throw Error(path + ": not a posesynth training checkpoint (bad magic)");
  }
  const uint32_t version = Get<uint32_t>(in, path, "version");
  if (version < 1 || version > kVersion) {
    throw Error(path + ": checkpoint version " + std::to_string(version) +
                ", this build reads versions 1 to " + std::to_string(kVersion));
  }
  TrainingState state;
  state.step = Get<int32_t>(in, path, "step");
  state.best_accuracy = Get<double>(in, path, "best accuracy");
  state.best_step = Get<int32_t>(in, path, "best step");
  const uint32_t rng_bytes = Get<uint32_t>(in, path, "rng state length");
  if (rng_bytes > kMaxRngStateBytes) {
    throw Error(path + ": implausible rng state length");
  }
  state.rng_state.resize(rng_bytes);
  if (!in.read(state.rng_state.data(), rng_bytes)) {
    throw Error(path + ": truncated checkpoint (reading rng state)");
  }
  const uint32_t rows = Get<uint32_t>(in, path, "log length");
  if (rows > kMaxRows || state.step < 0 ||
      rows != static_cast<uint32_t>(state.step)) {
    throw Error(path + ": log of " + std::to_string(rows) +
                " rows for a checkpoint at step " + std::to_string(state.step));
  }
  // Row by row, so that a row count the file does not hold costs no more
  // memory than the file itself.
  for (uint32_t r = 0; r < rows; ++r) {
    TrainingLogRow& row = state.log.emplace_back();
    row.step = Get<int32_t>(in, path, "log");
    if (version == 1) {
      for (double* v : {&row.energy_ground_truth, &row.mean_sample_energy,
                        &row.acceptance_rate, &row.learning_rate,
                        &row.validation_accuracy, &row.seconds}) {
        *v = Get<double>(in, path, "log");
      }
      continue;
    }
    for (double* v :
         {&row.energy_ground_truth, &row.mean_sample_energy,
          &row.min_sample_energy, &row.acceptance_rate, &row.learning_rate,
          &row.validation_accuracy, &row.seconds}) {
      *v = Get<double>(in, path, "log");
    }
    row.validation_instances = Get<int32_t>(in, path, "log");
    if (version >= 3) row.search_truth_share = Get<double>(in, path, "log");
    if (version >= 4) {
      for (double* v :
           {&row.chain_start_rotation_deg, &row.chain_start_translation_mm,
            &row.chain_rotation_deg, &row.chain_translation_mm}) {
        *v = Get<double>(in, path, "log");
      }
    }
    row.saturated_share = GetValues(in, path);
    row.gradient_norm = GetValues(in, path);
    row.step_norm = GetValues(in, path);
  }
  WeightsBlock current = ReadWeights(in, path);
  WeightsBlock best = ReadWeights(in, path);
  if (best.header.architecture != current.header.architecture) {
    throw Error(path + ": best and current weights differ in architecture");
  }
  state.header = current.header;
  state.parameters = std::move(current.parameters);
  state.best_parameters = std::move(best.parameters);
  if (version >= 5) {
    state.num_averaged = Get<int32_t>(in, path, "average count");
    if (state.num_averaged < 0 || state.num_averaged > state.step) {
      throw Error(
          path + ": an average of " + std::to_string(state.num_averaged) +
          " steps for a checkpoint at step " + std::to_string(state.step));
    }
    if (state.num_averaged > 0) {
      WeightsBlock average = ReadWeights(in, path);
      if (average.header.architecture != current.header.architecture) {
        throw Error(path +
                    ": averaged and current weights differ in architecture");
      }
      state.averaged_parameters = std::move(average.parameters);
    }
  }
  char end[sizeof(kEndMark)];
  if (!in.read(end, sizeof(end)) ||
      std::memcmp(end, kEndMark, sizeof(kEndMark)) != 0) {
    throw Error(path + ": checkpoint end mark missing (truncated or corrupt)");
  }
  return state;
}

}  // namespace posesynth

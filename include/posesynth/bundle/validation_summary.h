#pragma once

#include <string>

namespace posesynth {

// The count over all instances of posesynth_eval's summary.json.
struct ValidationCount {
  int num_correct = 0;
  int num_instances = 0;
  double percent_correct = 0.0;
};

// Throws posesynth::Error naming the file when it cannot be read or lacks
// the all_instances count.
ValidationCount ReadValidationCount(const std::string& summary_json_path);

}  // namespace posesynth

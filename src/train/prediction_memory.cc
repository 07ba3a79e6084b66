#include "posesynth/train/prediction_memory.h"

#include <unistd.h>

#include <cstdio>

#include "posesynth/core/error.h"

namespace posesynth {

double PhysicalMemoryBytes() {
  const double bytes = static_cast<double>(sysconf(_SC_PHYS_PAGES)) *
                       static_cast<double>(sysconf(_SC_PAGESIZE));
  return bytes > 0.0 ? bytes : 0.0;
}

void CheckPredictionsFit(const std::string& split, size_t num_frames,
                         size_t prediction_bytes,
                         const std::string& max_images_flag,
                         double physical_bytes) {
  const double needed_bytes =
      static_cast<double>(prediction_bytes) * num_frames;
  if (physical_bytes > 0.0 && needed_bytes > 0.75 * physical_bytes) {
    char message[320];
    std::snprintf(message, sizeof(message),
                  "%s: the forest predictions of %zu images would hold %.1f "
                  "GB (%.0f MB each), more than 3/4 of this machine's %.1f "
                  "GB: use fewer images (--%s)",
                  split.c_str(), num_frames, needed_bytes / 1e9,
                  prediction_bytes / 1e6, physical_bytes / 1e9,
                  max_images_flag.c_str());
    throw Error(message);
  }
}

}  // namespace posesynth

#pragma once

// The benchmarks' peak resident memory of the process, in MiB: VmHWM of
// /proc/self/status (0 where it cannot be read).

#include <fstream>
#include <string>

namespace posesynth {

inline double PeakResidentMiB() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kib = 0.0;
      status >> kib;
      return kib / 1024.0;
    }
  }
  return 0.0;
}

}  // namespace posesynth

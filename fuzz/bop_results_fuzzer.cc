#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/bop_results.h"

// A BOP results CSV, read by ReadBopResults.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = posesynth::WriteFuzzInput("results.csv", data, size);
  try {
    posesynth::ReadBopResults(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

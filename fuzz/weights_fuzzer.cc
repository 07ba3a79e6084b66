#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/cnn/weights_file.h"
#include "posesynth/core/error.h"

// A CNN weights file, read by ReadWeightsFile.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      posesynth::WriteFuzzInput("weights.pscnn", data, size);
  try {
    posesynth::ReadWeightsFile(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

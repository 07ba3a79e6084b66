#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/train/training_checkpoint.h"

// A training checkpoint of the CNN trainer, read by ReadCheckpoint.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      posesynth::WriteFuzzInput("checkpoint.bin", data, size);
  try {
    posesynth::ReadCheckpoint(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

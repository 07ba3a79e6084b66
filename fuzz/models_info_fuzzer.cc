#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/models_info.h"

// models_info.json of a BOP dataset, read by ReadModelsInfo.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      posesynth::WriteFuzzInput("models_info.json", data, size);
  try {
    posesynth::ReadModelsInfo(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

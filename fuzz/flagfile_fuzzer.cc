#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/flagfile.h"

// Runs in the scratch directory, so that the input may name itself
// (--flagfile=flagfile.flags) as a user's flagfile names its neighbours.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (chdir(posesynth::FuzzDirectory().c_str()) != 0) {
    std::perror("flagfile fuzzer: chdir");
    std::abort();
  }
  return 0;
}

// A flagfile, read by ReadFlagfile as every program reads its --flagfile.
// posesynth::Error is the reader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report, a hang) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  posesynth::WriteFuzzInput("flagfile.flags", data, size);
  try {
    posesynth::ReadFlagfile("flagfile.flags", [](const std::string& name) {
      return name.rfind("forest_", 0) == 0;
    });
  } catch (const posesynth::Error&) {
  }
  return 0;
}

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/image_io.h"

// A PNG, read as a colour, a depth and a mask image (ReadColorImage,
// ReadDepthImageMm, ReadMaskImage): each accepts it or throws.
// posesynth::Error is the readers' answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = posesynth::WriteFuzzInput("image.png", data, size);
  try {
    posesynth::ReadColorImage(path);
  } catch (const posesynth::Error&) {
  }
  try {
    posesynth::ReadDepthImageMm(path, 0.1);
  } catch (const posesynth::Error&) {
  }
  try {
    posesynth::ReadMaskImage(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

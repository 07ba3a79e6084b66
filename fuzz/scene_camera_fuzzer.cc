#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/bop_scene.h"

// scene_camera.json of a BOP scene, read by ReadSceneCameras.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      posesynth::WriteFuzzInput("scene_camera.json", data, size);
  try {
    posesynth::ReadSceneCameras(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

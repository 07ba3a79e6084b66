#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/bop_scene.h"

// scene_gt_info.json of a BOP scene, read by ReadSceneGroundTruthInfo.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      posesynth::WriteFuzzInput("scene_gt_info.json", data, size);
  try {
    posesynth::ReadSceneGroundTruthInfo(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/bop_dataset.h"

namespace {

// One image with intrinsics and no colour or depth image, so that
// BopDataset::LoadFrame takes the image size from camera.json.
constexpr char kSceneCamera[] =
    "{\"0\": {\"cam_K\": [572.4114, 0.0, 325.2611, 0.0, 573.57043, 242.04899, "
    "0.0, 0.0, 1.0], \"depth_scale\": 1.0}}";

}  // namespace

// A dataset's camera.json, read by BopDataset::LoadFrame for the image size.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  posesynth::WriteFuzzInput("dataset/test/000000/scene_camera.json",
                            reinterpret_cast<const uint8_t*>(kSceneCamera),
                            sizeof(kSceneCamera) - 1);
  posesynth::WriteFuzzInput("dataset/camera.json", data, size);
  try {
    const posesynth::BopDataset dataset(posesynth::FuzzDirectory() +
                                        "/dataset");
    dataset.LoadFrame("test", 0, 0);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/mesh.h"

// A mesh, read by ReadMesh (assimp): an input that starts with "ply" is
// written as a .ply file, any other as an .obj file.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report, a hang) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool is_ply = size >= 3 && std::memcmp(data, "ply", 3) == 0;
  const std::string path =
      posesynth::WriteFuzzInput(is_ply ? "mesh.ply" : "mesh.obj", data, size);
  try {
    posesynth::ReadMesh(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_input_file.h"
#include "posesynth/core/error.h"
#include "posesynth/forest/forest.h"

namespace {

// The forest file's checksum (FNV-1a, 64 bits, over everything before it).
uint64_t Fnv1a64(const uint8_t* data, size_t size) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < size; ++i) {
    hash ^= data[i];
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace

// A forest file, read by Forest::Load. The input is the file without its
// trailing checksum, which is appended here: a mutation would otherwise
// almost never get past the checksum to the parser.
// posesynth::Error is the loader's answer to a malformed file; any other
// outcome (a crash, another exception, a sanitizer report) is a bug.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string file(reinterpret_cast<const char*>(data), size);
  const uint64_t checksum = Fnv1a64(data, size);
  file.append(reinterpret_cast<const char*>(&checksum), sizeof(checksum));
  const std::string path = posesynth::WriteFuzzInput(
      "forest.bin", reinterpret_cast<const uint8_t*>(file.data()), file.size());
  try {
    posesynth::Forest::Load(path);
  } catch (const posesynth::Error&) {
  }
  return 0;
}

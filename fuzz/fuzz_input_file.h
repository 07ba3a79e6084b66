#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace posesynth {

// The fuzz targets' scratch directory: one per process, created on first use
// under $TMPDIR (or /tmp) and removed when the process exits.
const std::string& FuzzDirectory();

// Writes a fuzz input to FuzzDirectory()/relative_path, creating missing
// parent directories, and returns the file's path: the loaders of posesynth
// take paths, not buffers.
std::string WriteFuzzInput(const std::string& relative_path,
                           const uint8_t* data, size_t size);

}  // namespace posesynth

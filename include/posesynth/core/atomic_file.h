#pragma once

#include <string>

namespace posesynth {

// Writes `contents` to `path` whole or not at all: into `path` + ".partial"
// (missing parent directories created), then renamed onto `path`, which
// POSIX makes atomic. A reader, or a program killed while writing, sees the
// old file or the new one, never a part of one; a failed write leaves the
// old file untouched. Throws posesynth::Error naming the file.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace posesynth

#pragma once

#include <string>

#include "posesynth/io/mesh.h"

namespace posesynth {

// Writes the mesh as a binary little-endian PLY, as BOP ships its models:
// float x y z and nx ny nz per vertex, uchar red green blue when the mesh
// has colours, uchar-counted int vertex indices per face. Written
// atomically (a killed program leaves no half file); ReadMesh reads it back
// with the same vertices in the same order. Throws posesynth::Error naming
// the file when it cannot be written.
void WritePly(const std::string& path, const Mesh& mesh);

}  // namespace posesynth

#pragma once

#include <string>
#include <vector>

#include "posesynth/io/mesh.h"

namespace posesynth {

// The unit of a mesh file's coordinates; posesynth works in millimetres.
enum class MeshUnit { kMillimetre, kMetre };

// "mm" or "m"; throws posesynth::Error naming the flag otherwise.
MeshUnit ParseMeshUnit(const std::string& flag_name, const std::string& text);

// A user's mesh, made ready to be a BOP model.
struct ImportedMesh {
  Mesh mesh;  // millimetres, vertex colours where the file gives colour
  // Where the colours came from: "vertex colours", "texture <file>",
  // "material colour" or "none" (the renderer then shades it grey).
  std::string color_source;
  int subdivisions = 0;  // 1-to-4 splits applied to carry a texture
};

// Reads any mesh assimp reads (PLY, OBJ with MTL and texture images, glTF,
// STL, ...), all its parts merged in the scene's frame, scaled to
// millimetres. Colour, in order of preference: the file's vertex colours;
// the diffuse texture sampled (bilinear, repeated) at each vertex's texture
// coordinate, after splitting every triangle into 4 until the mean edge is
// below 1/100 of the bounding box diagonal or the mesh reaches 400k
// triangles (vertex colours cannot hold a texture finer than the mesh); the
// material's diffuse colour. Throws posesynth::Error naming the file when
// it is missing or unreadable, has no triangles, a non-finite vertex, all
// its vertices at one point, or names a texture image that cannot be read.
ImportedMesh ImportMesh(const std::string& path, MeshUnit unit);

// The warning, naming the file and the --mesh_unit flag, for a diameter
// that hints at the wrong unit (below 5 mm or above 5 m); empty otherwise.
std::string UnitWarning(const std::string& path, double diameter_mm);

}  // namespace posesynth

#pragma once

#include "posesynth/io/mesh.h"
#include "posesynth/io/models_info.h"

namespace posesynth {

// The largest distance between two vertices, in mm (BOP's "diameter", which
// the BOP toolkit computes over all pairs). Exact: a vertex p can be an end
// of a pair longer than the best pair D found so far only if
// |p - c| + max_q |q - c| > D for the bounding box centre c, so the pairs
// are searched among those vertices only, after D is seeded by a few
// farthest-point sweeps. 0 for fewer than two vertices.
double MeshDiameterMm(const Mesh& mesh);

// The models_info.json entry of a mesh without symmetries: its diameter and
// axis-aligned bounding box.
ModelInfo ModelInfoFromMesh(const Mesh& mesh);

}  // namespace posesynth

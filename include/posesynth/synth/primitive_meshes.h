#pragma once

#include <Eigen/Core>

#include "posesynth/core/rng.h"
#include "posesynth/io/mesh.h"

namespace posesynth {

// Simple coloured meshes for distractors and backgrounds, centred at the
// origin, with outward normals and per-vertex colours (RGB in [0, 1]).

// A box of the given edge lengths; each face subdivided into
// cells_per_edge^2 quads whose vertex colours vary slightly around a face
// colour near base_color.
Mesh MakeBox(const Eigen::Vector3f& size_mm, const Eigen::Vector3f& base_color,
             Rng& rng, int cells_per_edge = 4);

// A closed cylinder about the z axis, `segments` facets around.
Mesh MakeCylinder(float radius_mm, float height_mm,
                  const Eigen::Vector3f& base_color, Rng& rng,
                  int segments = 32);

// A square in the z = 0 plane (normal +z) of side size_mm, a grid of
// cells x cells quads whose vertex colours form a random texture: smooth
// multi-scale value noise, checkers or stripes in random colours.
Mesh MakeTexturedPlane(float size_mm, int cells, Rng& rng);

// A random box (edges 30-160 mm, height 30-250 mm) or cylinder (radius
// 15-60 mm, height 30-250 mm) in a random colour.
Mesh MakeRandomPrimitive(Rng& rng);

}  // namespace posesynth

#pragma once

#include <Eigen/Core>

#include "posesynth/core/rng.h"
#include "posesynth/io/mesh.h"

namespace posesynth {

// The centre of mass of a mesh taken as a solid of uniform density: the
// volume-weighted centroid of the tetrahedra (origin, a, b, c) of its
// triangles (divergence theorem). For a mesh that encloses no volume the
// mean of its vertices.
Eigen::Vector3d CenterOfMass(const Mesh& mesh);

// A stable resting orientation of a rigid object on a horizontal plane
// (normal +z), found by quasi-static toppling: the object starts in
// `initial` and, while the centre of mass does not project inside the
// convex hull of its contact points (those within contact_tolerance_mm of
// the lowest), it rotates about the hull edge (or the single contact point)
// beyond which the centre of mass lies, by the smallest angle that brings
// another vertex onto the plane. The centre of mass descends at every
// step; the result is a rotation R (object to world) whose supporting
// convex-hull face holds the projection of R * center_of_mass.
Eigen::Matrix3d RestingRotation(const Mesh& mesh,
                                const Eigen::Vector3d& center_of_mass,
                                const Eigen::Matrix3d& initial,
                                double contact_tolerance_mm = 0.5);

}  // namespace posesynth

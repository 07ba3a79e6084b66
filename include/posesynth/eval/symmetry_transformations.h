#pragma once

#include <vector>

#include "posesynth/core/pose.h"
#include "posesynth/io/models_info.h"

namespace posesynth {

// The BOP toolkit's max_sym_disc_step: the largest fraction of the object
// diameter that a point travels between two consecutive discretised rotations
// of a continuous symmetry (bop_toolkit, misc.get_symmetry_transformations).
constexpr double kBopMaxSymDiscStep = 0.01;

// The set of symmetry transformations S of an object model, as the BOP toolkit
// builds it (Hodan et al. 2020, Sec. 2.2), in the object frame: S x is
// indistinguishable from x.
//   discrete:   D = {I} u {symmetries_discrete of models_info.json};
//   continuous: for each axis a through offset o, the rotations by
//               k * 2 pi / n, k = 0..n-1, with n = ceil(pi / max_sym_disc_step)
//               (a point at distance diameter / 2 from the axis then travels at
//               most max_sym_disc_step * diameter per step, so n does not
//               depend on the diameter), R_k = Rot(a, k 2 pi / n),
//               t_k = o - R_k o;
//   combined:   {C_k * D_j} for all k, j when there are continuous ones,
//               D otherwise.
// The identity is always the first element. Throws posesynth::Error when
// max_sym_disc_step is not positive or an axis is zero.
std::vector<Pose> SymmetryTransformations(
    const ModelInfo& info, double max_sym_disc_step = kBopMaxSymDiscStep);

}  // namespace posesynth

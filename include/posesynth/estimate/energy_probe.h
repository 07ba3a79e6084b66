#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/energy/energy.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/estimate/pose_estimator.h"
#include "posesynth/eval/pose_errors.h"

namespace posesynth {

// Where an energy misses, measured on one annotated instance (issue 37's
// "why f misses"): two estimators on the same forest prediction and the same
// RANSAC hypotheses, the probed energy E_a (say the CNN's) and a reference
// E_b (Brachmann's), and for each
//   - its estimate and whether it is correct (ADD/ADD-S < 10% of the
//     diameter), the truth's energy and the estimate's under both energies;
//   - the truth's rank among its scored hypotheses and among the candidates
//     its refinement chose from (how many have a strictly lower energy), and
//     the rank of its best correct hypothesis;
//   - both energies along the path from the truth to its estimate
//     (PathPoses);
// and both energies around the truth along the six pixel-scaled tangent
// axes of the Ceres stage (AxisProfilePoses), and for a learned E_a which of
// its input channels carries its change along them and which carry its
// preference of its own estimate over the truth (ChannelSwapEnergies).

// Poses on the path from `from` to `to` at t = i / (n - 1), i = 0..n-1
// (InterpolatePose: the rotation's geodesic, a straight line in
// translation). Throws posesynth::Error for n < 2.
std::vector<Pose> PathPoses(const Pose& from, const Pose& to, int num_points);

// The six tangent axes of CeresRefinement (kTangentAxisNames), each scaled so
// that a unit moves the silhouette by about one pixel (PixelScaleTangentSteps).
// Axis-major: the pose at axis a and offset k (in px of motion) is
//   Plus(center, offsets_px[k] s_a e_a)   (ScaledSo3R3Manifold),
// at index a * offsets_px.size() + k.
std::vector<Pose> AxisProfilePoses(const Camera& camera, const Pose& center,
                                   double diameter_mm,
                                   const std::vector<double>& offsets_px);

// How many of `energies` are strictly below `value`: the rank of an energy
// `value` among them (0 = lowest).
int CountBelow(double value, const std::vector<double>& energies);

// The shape of a profile E(offset) sampled at increasing offsets: the offset
// of its lowest sample (of equally low ones, the nearest offset 0: a flat
// profile is lowest at the truth), and its strict local minima inside (a
// sample lower than both neighbours; the ends are not counted).
struct ProfileShape {
  double argmin_offset = 0.0;
  int interior_minima = 0;
};
ProfileShape DescribeProfile(const std::vector<double>& offsets,
                             const std::vector<double>& energies);

// One estimator's part of a probe record.
struct ProbedSearch {
  Pose estimate;
  bool found = false;    // the hypothesis stage made at least one hypothesis
  bool correct = false;  // ADD/ADD-S < 10% of the diameter
  double rotation_error_deg = 0.0;
  double translation_error_mm = 0.0;
  double estimate_energy_a = 0.0, estimate_energy_b = 0.0;
  int num_hypotheses = 0;
  int truth_rank_hypotheses = 0;  // hypotheses with a lower energy
  int num_candidates = 0;         // the refinement's candidates
  int truth_rank_candidates = 0;  // candidates with a lower energy
  // The rank by this search's energy of its lowest correct hypothesis; -1
  // when none is correct.
  int best_correct_hypothesis_rank = -1;
  // E_a and E_b along PathPoses(truth, estimate, path_points), and each
  // pose's criterion error in fractions of the diameter.
  std::vector<double> path_energy_a, path_energy_b, path_error_diameters;
};

struct EnergyProbeRecord {
  int scene_id = 0, im_id = 0, gt_index = 0, obj_id = 0;
  double visib_fract = 1.0;
  double truth_energy_a = 0.0, truth_energy_b = 0.0;
  ProbedSearch a, b;  // the search by E_a, by E_b
  // E_a and E_b at AxisProfilePoses(truth, profile_offsets_px).
  std::vector<double> profile_energy_a, profile_energy_b;
  // E_a and E_b at the truth on ShiftedDepth(depth, k s_tz) for each k of
  // depth_shifts_px.
  std::vector<double> depth_shift_energy_a, depth_shift_energy_b;
  // ChannelSwapEnergies(truth, AxisProfilePoses(truth, profile_offsets_px))
  // of E_a: channel c, axis a, offset k at (c * 6 + a) * offsets + k.
  std::vector<double> channel_swap_energy_a;
  // Between the truth H_gt and E_a's estimate H_a, for a learned E_a: its
  // networks' energies f(H_gt), f(H_a) (no alpha E_B term) and, for each
  // channel c (kCnnChannelNames),
  //   to_estimate[c] = f(x(H_gt) with channel c := x_c(H_a)),
  //   to_truth[c]    = f(x(H_a) with channel c := x_c(H_gt)):
  // where f prefers H_a (f(H_a) < f(H_gt)), the channels whose to_estimate
  // falls towards f(H_a) carry the preference on their own, and those whose
  // to_truth rises above f(H_gt) undo it on their own. Empty when not asked
  // for or when E_a found no estimate.
  double truth_network_energy_a = 0.0, estimate_network_energy_a = 0.0;
  std::vector<double> swap_to_estimate_a, swap_to_truth_a;
  // f(H_gt), f(H_a) with the probability channel -1 outside each pose's
  // render (WithChannelSet): f without the forest's evidence beyond
  // the silhouette; and f(H_gt) with the forest right on the truth's render,
  // the probability +1 there or the coordinates' error 0.
  double truth_probability_inside_energy_a = 0.0;
  double estimate_probability_inside_energy_a = 0.0;
  double truth_exact_probability_energy_a = 0.0;
  double truth_exact_coordinates_energy_a = 0.0;
};

// E_a's channel swaps of channel c along `axis` (n offsets) from a record
// that holds them.
std::vector<double> ChannelSwapProfile(const EnergyProbeRecord& record,
                                       int channel, int axis, size_t n);

struct EnergyProbeOptions {
  int path_points = 11;                    // t = 0, 0.1, ..., 1
  std::vector<double> profile_offsets_px;  // empty: no profiles
  std::vector<double> depth_shifts_px;     // empty: no depth shifts
  // E_a's channel swaps along the profiles (E_a must be a CnnEnergy and the
  // profiles must be asked for).
  bool channel_swaps = false;
  // E_a's channel swaps between the truth and its estimate (E_a must be a
  // CnnEnergy; needs no profiles).
  bool estimate_channel_swaps = false;
};

// Probes one instance. The two estimators share the hypothesis stage's
// random stream, Rng(seed).Fork(2 key) (key: AblationInstanceKey), so they
// refine the same RANSAC hypotheses, scored by their own energies;
// refinement draws from Rng(seed).Fork(2 key + 1), as posesynth_ablate does.
// Each estimator's energy must be the energy of its own search (no search
// energy). estimator_a.energy() is E_a, estimator_b.energy() is E_b.
EnergyProbeRecord ProbeInstance(PoseEstimator& estimator_a,
                                PoseEstimator& estimator_b,
                                const Observation& observation,
                                const Pose& truth, const PoseErrors& errors,
                                const EnergyProbeOptions& options,
                                uint64_t seed, uint64_t key);

// The records as CSV: one row per instance (probe_instances.csv), one per
// path point (probe_paths.csv: search a or b, t, E_a, E_b, error), one per
// profile sample (probe_profiles.csv: axis, offset_px, E_a, E_b).
std::string ProbeInstancesCsv(const std::vector<EnergyProbeRecord>& records);
std::string ProbePathsCsv(const std::vector<EnergyProbeRecord>& records);
std::string ProbeProfilesCsv(const std::vector<EnergyProbeRecord>& records,
                             const std::vector<double>& offsets_px);
// One row per depth shift (probe_depth_shifts.csv: shift_px, E_a, E_b).
std::string ProbeDepthShiftsCsv(const std::vector<EnergyProbeRecord>& records,
                                const std::vector<double>& shifts_px);
// One row per channel swap (probe_channel_swaps.csv: channel, axis,
// offset_px, E_a's network energy).
std::string ProbeChannelSwapsCsv(const std::vector<EnergyProbeRecord>& records,
                                 const std::vector<double>& offsets_px);
// One row per instance with swaps between the truth and E_a's estimate
// (probe_estimate_swaps.csv: a_correct, f(H_gt), f(H_a), to_estimate_<c>,
// to_truth_<c> for each channel c, f(H_gt) and f(H_a) with the probability
// inside the render alone, f(H_gt) with the exact probability and with the
// exact coordinates on the render).
std::string ProbeEstimateSwapsCsv(
    const std::vector<EnergyProbeRecord>& records);

}  // namespace posesynth

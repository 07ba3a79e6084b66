#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "posesynth/estimate/energy_probe.h"

namespace posesynth {

// What posesynth_probe_energy prints and draws from its EnergyProbeRecords.

// One group of instances (by occlusion and by which search is correct) and
// what the probe found there, for the search by E_a ("a") and by E_b ("b").
struct ProbeGroupRow {
  std::string group;
  int instances = 0;
  struct Search {
    int wrong = 0;
    // Of its wrong estimates: E(truth) < E(estimate) under its own energy
    // (the search missed a better pose: Krull et al. 2015, Sec. 5).
    int truth_lower = 0;
    // Of those wrong: a correct hypothesis was among its hypotheses.
    int correct_hypothesis_available = 0;
    double median_truth_rank_candidates = 0.0;  // of the wrong ones
    double median_rotation_error_deg = 0.0;     // of the wrong ones
    double median_translation_error_mm = 0.0;   // of the wrong ones
    // Of the wrong ones, the energy along the path truth -> estimate
    // (PathShape): falls all the way, or rises above both ends.
    int path_descends = 0;
    int path_barrier = 0;
  } a, b;
};

// The shape of an energy sampled along a path: `descends` when every step is
// non-increasing (the energy slopes from the first pose to the last: the
// first is no local minimum along it), `barrier` when an interior sample is
// higher than both ends (two basins).
struct PathShape {
  bool descends = false;
  bool barrier = false;
};
PathShape DescribePath(const std::vector<double>& energies);

// Groups: "all", and by occlusion (1 - visib_fract below / from
// occlusion_split) the instances that only a gets right, that only b gets
// right, and that neither does.
std::vector<ProbeGroupRow> SummariseProbe(
    const std::vector<EnergyProbeRecord>& records, double occlusion_split);
std::string ProbeGroupTable(const std::vector<ProbeGroupRow>& rows,
                            const std::string& name_a,
                            const std::string& name_b);

// Per energy and tangent axis, over the instances with profiles: the median
// |offset| of the profile's lowest sample (px; 0 when the truth is the
// lowest), the share of instances whose lowest sample is the truth, and the
// mean number of interior local minima.
std::string ProbeProfileTable(const std::vector<EnergyProbeRecord>& records,
                              const std::vector<double>& offsets_px,
                              const std::string& name_a,
                              const std::string& name_b);

// Depth asymmetry at the truth, per energy and k > 0 of the shifts whose -k
// is a shift too: the median over instances of E(depth + k) - E(depth - k)
// (the observed surface k depth pixels behind the rendered one minus k in
// front, ShiftedDepth), and beside it, where the profiles hold tz at -k and
// +k, the median of E(tz - k) - E(tz + k) (the pose k pixels in front minus
// behind: the same depth channels, with the window and silhouette moved).
// Positive: the energy penalises an observation behind the model more.
std::string ProbeDepthShiftTable(const std::vector<EnergyProbeRecord>& records,
                                 const std::vector<double>& shifts_px,
                                 const std::vector<double>& profile_offsets_px,
                                 const std::string& name_a,
                                 const std::string& name_b);

// Which input channel of E_a moves its minimum (the records' channel swaps):
// per row, f along the profiles with every channel moved (E_a's profile) and
// with one channel moved at a time (ChannelSwapEnergies), the mean signed
// offset of the lowest sample per axis (px, positive along the axis: for tz
// behind the truth), and along tz the median E(tz - k) - E(tz + k) for each
// k > 0 of the offsets (positive: the pose in front costs more).
std::string ProbeChannelSwapTable(const std::vector<EnergyProbeRecord>& records,
                                  const std::vector<double>& offsets_px,
                                  const std::string& name_a);

// Which input channels make E_a's networks prefer its wrong estimate H_a to
// the truth (the records' swaps between them), over the wrong estimates with
// gap = f(H_gt) - f(H_a) > 0: per channel c the median share of the gap it
// carries on its own, (f(H_gt) - to_estimate[c]) / gap, the median share it
// takes back on its own, (to_truth[c] - f(H_a)) / gap, and how many of the
// estimates it alone undoes (to_truth[c] > f(H_gt)). Both shares are 1 for a
// channel that carries the whole preference, 0 for one that carries none.
std::string ProbeEstimateSwapTable(
    const std::vector<EnergyProbeRecord>& records, const std::string& name_a);

// The profiles as one panel per tangent axis: for each energy the median
// over instances of its profile normalised to [0, 1] (E - min) / (max - min)
// per instance, with the 25th and 75th percentiles. CV_8UC3 BGR on white.
cv::Mat DrawProbeProfiles(const std::vector<EnergyProbeRecord>& records,
                          const std::vector<double>& offsets_px,
                          const std::string& name_a, const std::string& name_b);

// The energies along the path from the truth (t = 0) to the search's
// estimate (t = 1) for the wrong estimates of the search by E_a (left) and
// of the search by E_b (right), each energy normalised per instance as above,
// median and quartiles. CV_8UC3 BGR on white.
cv::Mat DrawProbePaths(const std::vector<EnergyProbeRecord>& records,
                       const std::string& name_a, const std::string& name_b);

}  // namespace posesynth

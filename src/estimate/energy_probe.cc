#include "posesynth/estimate/energy_probe.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "posesynth/core/error.h"
#include "posesynth/core/rng.h"
#include "posesynth/core/se3.h"
#include "posesynth/core/so3_r3_manifold.h"
#include "posesynth/energy/channel_swap.h"
#include "posesynth/energy/shifted_depth.h"
#include "posesynth/estimate/ceres_refinement.h"

namespace posesynth {

std::vector<Pose> PathPoses(const Pose& from, const Pose& to, int num_points) {
  if (num_points < 2) {
    throw Error("PathPoses: need at least 2 points, got " +
                std::to_string(num_points));
  }
  std::vector<Pose> poses;
  poses.reserve(num_points);
  for (int i = 0; i < num_points; ++i) {
    poses.push_back(
        InterpolatePose(from, to, static_cast<double>(i) / (num_points - 1)));
  }
  return poses;
}

std::vector<Pose> AxisProfilePoses(const Camera& camera, const Pose& center,
                                   double diameter_mm,
                                   const std::vector<double>& offsets_px) {
  const ScaledSo3R3Manifold manifold(
      PixelScaleTangentSteps(camera, center, diameter_mm));
  const PoseParameters x = PoseToParameters(center);
  std::vector<Pose> poses;
  poses.reserve(kPoseTangentSize * offsets_px.size());
  for (int axis = 0; axis < kPoseTangentSize; ++axis) {
    for (const double offset : offsets_px) {
      Vector6d u = Vector6d::Zero();
      u[axis] = offset;
      PoseParameters moved;
      manifold.Plus(x.data(), u.data(), moved.data());
      poses.push_back(PoseFromParameters(moved.data()));
    }
  }
  return poses;
}

std::vector<double> ChannelSwapProfile(const EnergyProbeRecord& record,
                                       int channel, int axis, size_t n) {
  const auto first = record.channel_swap_energy_a.begin() +
                     (channel * kPoseTangentSize + axis) * n;
  return std::vector<double>(first, first + n);
}

int CountBelow(double value, const std::vector<double>& energies) {
  return static_cast<int>(std::count_if(energies.begin(), energies.end(),
                                        [&](double e) { return e < value; }));
}

ProfileShape DescribeProfile(const std::vector<double>& offsets,
                             const std::vector<double>& energies) {
  if (offsets.size() != energies.size() || offsets.empty()) {
    throw Error("DescribeProfile: " + std::to_string(offsets.size()) +
                " offsets for " + std::to_string(energies.size()) +
                " energies");
  }
  ProfileShape shape;
  size_t lowest = 0;
  for (size_t i = 1; i < energies.size(); ++i) {
    if (energies[i] < energies[lowest] ||
        (energies[i] == energies[lowest] &&
         std::abs(offsets[i]) < std::abs(offsets[lowest])))
      lowest = i;
  }
  shape.argmin_offset = offsets[lowest];
  for (size_t i = 1; i + 1 < energies.size(); ++i) {
    if (energies[i] < energies[i - 1] && energies[i] < energies[i + 1])
      ++shape.interior_minima;
  }
  return shape;
}

namespace {

std::vector<double> Energies(const std::vector<ScoredPose>& poses) {
  std::vector<double> energies;
  energies.reserve(poses.size());
  for (const ScoredPose& pose : poses) energies.push_back(pose.energy);
  return energies;
}

// One estimator's search, and the truth's place in it by its energy.
ProbedSearch Search(PoseEstimator& estimator, const Observation& observation,
                    const Pose& truth, double truth_energy,
                    const PoseErrors& errors, uint64_t seed, uint64_t key) {
  if (&estimator.search_energy() != &estimator.energy()) {
    throw Error("ProbeInstance: an estimator with a separate search energy");
  }
  ProbedSearch search;
  Rng hypothesis_rng = Rng(seed).Fork(2 * key);
  const std::vector<ScoredPose> hypotheses =
      estimator.ScoredHypotheses(observation, hypothesis_rng);
  search.num_hypotheses = static_cast<int>(hypotheses.size());
  if (hypotheses.empty()) return search;
  search.found = true;
  search.truth_rank_hypotheses = CountBelow(truth_energy, Energies(hypotheses));
  for (size_t i = 0; i < hypotheses.size(); ++i) {
    if (errors.IsCorrect(hypotheses[i].pose, truth)) {
      search.best_correct_hypothesis_rank = static_cast<int>(i);
      break;
    }
  }
  // Refine chooses among the scheme's candidates and the best hypothesis.
  Rng scheme_rng = Rng(seed).Fork(2 * key + 1);
  std::vector<ScoredPose> candidates = estimator.scheme().Candidates(
      observation, estimator.energy(), hypotheses, scheme_rng);
  candidates.push_back(hypotheses.front());
  search.num_candidates = static_cast<int>(candidates.size());
  search.truth_rank_candidates = CountBelow(truth_energy, Energies(candidates));
  const ScoredPose& chosen =
      *std::min_element(candidates.begin(), candidates.end(),
                        [](const ScoredPose& x, const ScoredPose& y) {
                          return x.energy < y.energy;
                        });
  search.estimate = chosen.pose;
  search.correct = errors.IsCorrect(chosen.pose, truth);
  search.rotation_error_deg = PoseErrors::RotationErrorDeg(chosen.pose, truth);
  search.translation_error_mm =
      PoseErrors::TranslationErrorMm(chosen.pose, truth);
  return search;
}

// Both energies at the estimate and along the path to it from the truth.
void ScorePath(ProbedSearch& search, Energy& energy_a, Energy& energy_b,
               const Observation& observation, const Pose& truth,
               const PoseErrors& errors, int path_points) {
  if (!search.found) return;
  const std::vector<Pose> path = PathPoses(truth, search.estimate, path_points);
  search.path_energy_a = energy_a.EvaluateBatch(observation, path);
  search.path_energy_b = energy_b.EvaluateBatch(observation, path);
  search.estimate_energy_a = search.path_energy_a.back();
  search.estimate_energy_b = search.path_energy_b.back();
  for (const Pose& pose : path) {
    search.path_error_diameters.push_back(errors.CriterionErrorMm(pose, truth) /
                                          errors.diameter_mm());
  }
}

}  // namespace

EnergyProbeRecord ProbeInstance(PoseEstimator& estimator_a,
                                PoseEstimator& estimator_b,
                                const Observation& observation,
                                const Pose& truth, const PoseErrors& errors,
                                const EnergyProbeOptions& options,
                                uint64_t seed, uint64_t key) {
  Energy& energy_a = estimator_a.energy();
  Energy& energy_b = estimator_b.energy();
  auto* cnn_a = dynamic_cast<CnnEnergy*>(&energy_a);
  if (options.channel_swaps &&
      (options.profile_offsets_px.empty() || cnn_a == nullptr)) {
    throw Error(
        "ProbeInstance: channel swaps need profiles and a CNN energy as E_a");
  }
  if (options.estimate_channel_swaps && cnn_a == nullptr) {
    throw Error(
        "ProbeInstance: channel swaps at the estimate need a CNN energy as "
        "E_a");
  }
  EnergyProbeRecord record;
  record.truth_energy_a = energy_a.Evaluate(observation, truth);
  record.truth_energy_b = energy_b.Evaluate(observation, truth);
  record.a = Search(estimator_a, observation, truth, record.truth_energy_a,
                    errors, seed, key);
  record.b = Search(estimator_b, observation, truth, record.truth_energy_b,
                    errors, seed, key);
  ScorePath(record.a, energy_a, energy_b, observation, truth, errors,
            options.path_points);
  ScorePath(record.b, energy_a, energy_b, observation, truth, errors,
            options.path_points);
  if (options.estimate_channel_swaps && record.a.found) {
    const Pose& estimate = record.a.estimate;
    // One render of each: inputs 0 (the truth) and 1 (the estimate).
    const CnnInput both = cnn_a->MakeInput(observation, {truth, estimate});
    const std::vector<double> f = cnn_a->NetworkEnergies(both);
    record.truth_network_energy_a = f[0];
    record.estimate_network_energy_a = f[1];
    record.swap_to_estimate_a =
        ChannelSwapEnergies(*cnn_a, observation, truth, {estimate});
    record.swap_to_truth_a =
        ChannelSwapEnergies(*cnn_a, observation, estimate, {truth});
    constexpr int kProbability = 4, kCoordinates = 5;
    const std::vector<double> inside = cnn_a->NetworkEnergies(
        WithChannelSet(both, kProbability, -1.0f, RenderRegion::kOutside));
    record.truth_probability_inside_energy_a = inside[0];
    record.estimate_probability_inside_energy_a = inside[1];
    record.truth_exact_probability_energy_a = cnn_a->NetworkEnergies(
        WithChannelSet(both, kProbability, 1.0f, RenderRegion::kInside))[0];
    record.truth_exact_coordinates_energy_a = cnn_a->NetworkEnergies(
        WithChannelSet(both, kCoordinates, 0.0f, RenderRegion::kInside))[0];
  }
  if (!options.profile_offsets_px.empty()) {
    const std::vector<Pose> profile = AxisProfilePoses(
        *observation.camera, truth, observation.model->info.diameter_mm,
        options.profile_offsets_px);
    record.profile_energy_a = energy_a.EvaluateBatch(observation, profile);
    record.profile_energy_b = energy_b.EvaluateBatch(observation, profile);
    if (options.channel_swaps) {
      record.channel_swap_energy_a =
          ChannelSwapEnergies(*cnn_a, observation, truth, profile);
    }
  }
  if (!options.depth_shifts_px.empty()) {
    const double step_mm = PixelScaleTangentSteps(
        *observation.camera, truth, observation.model->info.diameter_mm)[5];
    for (const double shift_px : options.depth_shifts_px) {
      const cv::Mat depth =
          ShiftedDepth(*observation.depth_mm, shift_px * step_mm);
      Observation shifted = observation;
      shifted.depth_mm = &depth;
      record.depth_shift_energy_a.push_back(energy_a.Evaluate(shifted, truth));
      record.depth_shift_energy_b.push_back(energy_b.Evaluate(shifted, truth));
    }
  }
  return record;
}

namespace {

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

void InstanceKey(std::ostringstream& out, const EnergyProbeRecord& r) {
  out << r.scene_id << ',' << r.im_id << ',' << r.gt_index << ',' << r.obj_id;
}

}  // namespace

std::string ProbeInstancesCsv(const std::vector<EnergyProbeRecord>& records) {
  std::ostringstream out;
  out << "scene_id,im_id,gt_index,obj_id,visib_fract,truth_energy_a,"
         "truth_energy_b";
  for (const char* s : {"a", "b"}) {
    for (const char* column :
         {"correct", "rotation_error_deg", "translation_error_mm",
          "estimate_energy_a", "estimate_energy_b", "num_hypotheses",
          "truth_rank_hypotheses", "num_candidates", "truth_rank_candidates",
          "best_correct_hypothesis_rank"}) {
      out << ',' << s << '_' << column;
    }
  }
  out << '\n';
  for (const EnergyProbeRecord& r : records) {
    InstanceKey(out, r);
    out << ',' << Number(r.visib_fract) << ',' << Number(r.truth_energy_a)
        << ',' << Number(r.truth_energy_b);
    for (const ProbedSearch* s : {&r.a, &r.b}) {
      out << ',' << (s->correct ? 1 : 0) << ',' << Number(s->rotation_error_deg)
          << ',' << Number(s->translation_error_mm) << ','
          << Number(s->estimate_energy_a) << ',' << Number(s->estimate_energy_b)
          << ',' << s->num_hypotheses << ',' << s->truth_rank_hypotheses << ','
          << s->num_candidates << ',' << s->truth_rank_candidates << ','
          << s->best_correct_hypothesis_rank;
    }
    out << '\n';
  }
  return out.str();
}

std::string ProbePathsCsv(const std::vector<EnergyProbeRecord>& records) {
  std::ostringstream out;
  out << "scene_id,im_id,gt_index,obj_id,search,t,energy_a,energy_b,"
         "error_diameters\n";
  for (const EnergyProbeRecord& r : records) {
    for (const char* name : {"a", "b"}) {
      const ProbedSearch& s = name[0] == 'a' ? r.a : r.b;
      const size_t n = s.path_energy_a.size();
      for (size_t i = 0; i < n; ++i) {
        InstanceKey(out, r);
        out << ',' << name << ',' << Number(static_cast<double>(i) / (n - 1))
            << ',' << Number(s.path_energy_a[i]) << ','
            << Number(s.path_energy_b[i]) << ','
            << Number(s.path_error_diameters[i]) << '\n';
      }
    }
  }
  return out.str();
}

std::string ProbeProfilesCsv(const std::vector<EnergyProbeRecord>& records,
                             const std::vector<double>& offsets_px) {
  std::ostringstream out;
  out << "scene_id,im_id,gt_index,obj_id,axis,offset_px,energy_a,energy_b\n";
  const size_t n = offsets_px.size();
  for (const EnergyProbeRecord& r : records) {
    if (r.profile_energy_a.size() != kPoseTangentSize * n) continue;
    for (int axis = 0; axis < kPoseTangentSize; ++axis) {
      for (size_t k = 0; k < n; ++k) {
        InstanceKey(out, r);
        out << ',' << kTangentAxisNames[axis] << ',' << Number(offsets_px[k])
            << ',' << Number(r.profile_energy_a[axis * n + k]) << ','
            << Number(r.profile_energy_b[axis * n + k]) << '\n';
      }
    }
  }
  return out.str();
}

std::string ProbeDepthShiftsCsv(const std::vector<EnergyProbeRecord>& records,
                                const std::vector<double>& shifts_px) {
  std::ostringstream out;
  out << "scene_id,im_id,gt_index,obj_id,shift_px,energy_a,energy_b\n";
  for (const EnergyProbeRecord& r : records) {
    if (r.depth_shift_energy_a.size() != shifts_px.size()) continue;
    for (size_t k = 0; k < shifts_px.size(); ++k) {
      InstanceKey(out, r);
      out << ',' << Number(shifts_px[k]) << ','
          << Number(r.depth_shift_energy_a[k]) << ','
          << Number(r.depth_shift_energy_b[k]) << '\n';
    }
  }
  return out.str();
}

std::string ProbeChannelSwapsCsv(const std::vector<EnergyProbeRecord>& records,
                                 const std::vector<double>& offsets_px) {
  std::ostringstream out;
  out << "scene_id,im_id,gt_index,obj_id,channel,axis,offset_px,energy_a\n";
  const size_t n = offsets_px.size();
  for (const EnergyProbeRecord& r : records) {
    if (r.channel_swap_energy_a.size() !=
        CnnEnergy::kNumChannels * kPoseTangentSize * n)
      continue;
    for (int c = 0; c < CnnEnergy::kNumChannels; ++c) {
      for (int axis = 0; axis < kPoseTangentSize; ++axis) {
        const std::vector<double> swaps = ChannelSwapProfile(r, c, axis, n);
        for (size_t k = 0; k < n; ++k) {
          InstanceKey(out, r);
          out << ',' << kCnnChannelNames[c] << ',' << kTangentAxisNames[axis]
              << ',' << Number(offsets_px[k]) << ',' << Number(swaps[k])
              << '\n';
        }
      }
    }
  }
  return out.str();
}

std::string ProbeEstimateSwapsCsv(
    const std::vector<EnergyProbeRecord>& records) {
  constexpr size_t kChannels = CnnEnergy::kNumChannels;
  std::ostringstream out;
  out << "scene_id,im_id,gt_index,obj_id,visib_fract,a_correct,"
         "truth_network_energy,estimate_network_energy";
  for (const char* side : {"to_estimate_", "to_truth_"})
    for (const char* channel : kCnnChannelNames) out << ',' << side << channel;
  out << ",truth_probability_inside,estimate_probability_inside,"
         "truth_exact_probability,truth_exact_coordinates\n";
  for (const EnergyProbeRecord& r : records) {
    if (r.swap_to_estimate_a.size() != kChannels ||
        r.swap_to_truth_a.size() != kChannels)
      continue;
    InstanceKey(out, r);
    out << ',' << Number(r.visib_fract) << ',' << (r.a.correct ? 1 : 0) << ','
        << Number(r.truth_network_energy_a) << ','
        << Number(r.estimate_network_energy_a);
    for (const std::vector<double>* side :
         {&r.swap_to_estimate_a, &r.swap_to_truth_a})
      for (const double e : *side) out << ',' << Number(e);
    out << ',' << Number(r.truth_probability_inside_energy_a) << ','
        << Number(r.estimate_probability_inside_energy_a) << ','
        << Number(r.truth_exact_probability_energy_a) << ','
        << Number(r.truth_exact_coordinates_energy_a) << '\n';
  }
  return out.str();
}

}  // namespace posesynth

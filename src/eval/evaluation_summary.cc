#include "posesynth/eval/evaluation_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

nlohmann::json PercentJson(const AccuracyCount& count) {
  const double percent = count.PercentCorrect();
  return std::isnan(percent) ? nlohmann::json(nullptr)
                             : nlohmann::json(percent);
}

nlohmann::json CountJson(const AccuracyCount& count) {
  return {{"num_correct", count.num_correct},
          {"num_instances", count.num_instances},
          {"percent_correct", PercentJson(count)}};
}

std::string FormatPercent(double percent) {
  if (std::isnan(percent)) return "     -";
  char text[16];
  std::snprintf(text, sizeof(text), "%6.2f", percent);
  return text;
}

std::string FormatRow(const std::string& label, const AccuracyCount& count) {
  char text[96];
  std::snprintf(text, sizeof(text), "%-22s %7d %9d   %s\n", label.c_str(),
                count.num_correct, count.num_instances,
                FormatPercent(count.PercentCorrect()).c_str());
  return text;
}

std::string BinLabel(int bin) {
  return std::to_string(bin * 10) + "-" + std::to_string(bin * 10 + 10) + "%";
}

}  // namespace

double AccuracyCount::PercentCorrect() const {
  if (num_instances == 0) return std::nan("");
  return 100.0 * num_correct / num_instances;
}

int OcclusionBin(double visib_fract) {
  if (std::isnan(visib_fract)) return -1;
  const double occlusion = std::clamp(1.0 - visib_fract, 0.0, 1.0);
  const int bin = static_cast<int>(
      std::floor(occlusion * kNumOcclusionBins * (1.0 + 1e-9)));
  return std::min(bin, kNumOcclusionBins - 1);
}

EvaluationSummary Summarize(const Evaluation& evaluation) {
  EvaluationSummary summary;
  summary.correct_fraction_of_diameter =
      evaluation.correct_fraction_of_diameter;
  summary.num_unmatched_estimates = evaluation.num_unmatched_estimates;
  summary.num_ignored_estimates = evaluation.num_ignored_estimates;
  for (const InstanceEvaluation& instance : evaluation.instances) {
    const int correct = instance.correct ? 1 : 0;
    AccuracyCount& object = summary.by_object[instance.obj_id];
    object.num_correct += correct;
    ++object.num_instances;
    summary.all_instances.num_correct += correct;
    ++summary.all_instances.num_instances;
    if (!instance.has_estimate) ++summary.num_missing_estimates;
    const int bin = OcclusionBin(instance.visib_fract);
    if (bin < 0) {
      ++summary.num_unknown_visibility;
    } else {
      summary.by_occlusion[bin].num_correct += correct;
      ++summary.by_occlusion[bin].num_instances;
    }
  }
  double sum = 0.0;
  for (const auto& entry : summary.by_object) {
    sum += entry.second.PercentCorrect();
  }
  summary.mean_over_objects_percent =
      summary.by_object.empty() ? std::nan("") : sum / summary.by_object.size();
  return summary;
}

std::string FormatSummaryTable(const EvaluationSummary& summary) {
  std::ostringstream out;
  char criterion[128];
  std::snprintf(
      criterion, sizeof(criterion),
      "Correct: ADD (ADD-S for symmetric objects) < %.3g x diameter\n",
      summary.correct_fraction_of_diameter);
  out << criterion << '\n';
  out << "object                 correct instances  % correct\n";
  out << "---------------------- ------- ---------  ---------\n";
  for (const auto& [obj_id, count] : summary.by_object) {
    out << FormatRow("obj " + std::to_string(obj_id), count);
  }
  out << "---------------------- ------- ---------  ---------\n";
  char mean[96];
  std::snprintf(mean, sizeof(mean), "%-22s %7s %9s   %s\n", "mean over objects",
                "", "",
                FormatPercent(summary.mean_over_objects_percent).c_str());
  out << mean;
  out << FormatRow("all instances", summary.all_instances);
  out << '\n';
  out << "occlusion (1-visib)    correct instances  % correct\n";
  out << "---------------------- ------- ---------  ---------\n";
  for (int bin = 0; bin < kNumOcclusionBins; ++bin) {
    out << FormatRow(BinLabel(bin), summary.by_occlusion[bin]);
  }
  if (summary.num_unknown_visibility > 0) {
    out << "(" << summary.num_unknown_visibility
        << " instances without visib_fract are in no bin)\n";
  }
  out << '\n'
      << "missing estimates (counted wrong): " << summary.num_missing_estimates
      << '\n';
  out << "estimates matched to no instance: " << summary.num_unmatched_estimates
      << '\n';
  out << "estimates outside the evaluation: " << summary.num_ignored_estimates
      << '\n';
  return out.str();
}

namespace {

nlohmann::json CurveJson(const RecallCurve& curve) {
  return {{"thresholds", curve.thresholds},
          {"recalls", curve.recalls},
          {"average_recall", curve.average_recall}};
}

nlohmann::json RecallsJson(const Bop19Recalls& recalls) {
  return {{"num_targets", recalls.num_targets},
          {"ar", recalls.ar},
          {"ar_vsd", recalls.vsd.average_recall},
          {"ar_mssd", recalls.mssd.average_recall},
          {"ar_mspd", recalls.mspd.average_recall},
          {"vsd", CurveJson(recalls.vsd)},
          {"mssd", CurveJson(recalls.mssd)},
          {"mspd", CurveJson(recalls.mspd)}};
}

}  // namespace

void WriteSummaryJson(const std::string& path, const EvaluationSummary& summary,
                      const Bop19Score* bop19) {
  nlohmann::json json;
  json["criterion"] =
      "ADD (ADD-S for symmetric objects) below "
      "correct_fraction_of_diameter times the diameter";
  json["correct_fraction_of_diameter"] = summary.correct_fraction_of_diameter;
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& [obj_id, count] : summary.by_object) {
    nlohmann::json object = CountJson(count);
    object["obj_id"] = obj_id;
    objects.push_back(object);
  }
  json["objects"] = objects;
  json["mean_over_objects_percent_correct"] =
      std::isnan(summary.mean_over_objects_percent)
          ? nlohmann::json(nullptr)
          : nlohmann::json(summary.mean_over_objects_percent);
  json["all_instances"] = CountJson(summary.all_instances);
  nlohmann::json bins = nlohmann::json::array();
  for (int bin = 0; bin < kNumOcclusionBins; ++bin) {
    nlohmann::json entry = CountJson(summary.by_occlusion[bin]);
    entry["occlusion_min"] = bin / static_cast<double>(kNumOcclusionBins);
    entry["occlusion_max"] = (bin + 1) / static_cast<double>(kNumOcclusionBins);
    bins.push_back(entry);
  }
  json["occlusion_bins"] = bins;
  json["num_missing_estimates"] = summary.num_missing_estimates;
  json["num_unknown_visibility"] = summary.num_unknown_visibility;
  json["num_unmatched_estimates"] = summary.num_unmatched_estimates;
  json["num_ignored_estimates"] = summary.num_ignored_estimates;
  if (bop19 != nullptr) {
    nlohmann::json bop = RecallsJson(bop19->all);
    bop["protocol"] =
        "BOP 2019: VSD (thresholds tau-major), MSSD (fractions of the "
        "diameter), MSPD (px at 640 wide)";
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& [obj_id, recalls] : bop19->objects) {
      nlohmann::json object = RecallsJson(recalls);
      object["obj_id"] = obj_id;
      objects.push_back(object);
    }
    bop["objects"] = objects;
    json["bop19"] = bop;
  }

  WriteFileAtomically(path, json.dump(2) + "\n");
}

}  // namespace posesynth

#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "posesynth/eval/bop19_score.h"
#include "posesynth/eval/evaluation.h"

namespace posesynth {

// How many of a set of instances have a correct pose.
struct AccuracyCount {
  int num_correct = 0;
  int num_instances = 0;
  double PercentCorrect() const;  // NaN for an empty set
};

// Occlusion bins of the paper's Fig. 5 (Krull et al. 2015, Sec. 4.1): the
// occlusion 1 - visib_fract in 10% bins; bin b holds [b/10, (b+1)/10), the
// last also 1.
constexpr int kNumOcclusionBins = 10;
// The bin of an instance, -1 when visib_fract is NaN. A relative tolerance of
// 1e-9 puts a value like 1 - 0.9 = 0.0999... into the bin of 0.1.
int OcclusionBin(double visib_fract);

// The summary of an evaluation: percent correct per object, on average over
// objects (the paper's average, Fig. 4), over all instances, and by occlusion.
struct EvaluationSummary {
  double correct_fraction_of_diameter = 0.0;
  std::map<int, AccuracyCount> by_object;  // by obj_id
  double mean_over_objects_percent = 0.0;  // NaN without objects
  AccuracyCount all_instances;
  std::array<AccuracyCount, kNumOcclusionBins> by_occlusion;
  int num_missing_estimates = 0;    // instances without an estimate
  int num_unknown_visibility = 0;   // instances outside every bin
  int num_unmatched_estimates = 0;  // see Evaluation
  int num_ignored_estimates = 0;
};

EvaluationSummary Summarize(const Evaluation& evaluation);

// A readable text table: one row per object, the averages, then one row per
// occlusion bin.
std::string FormatSummaryTable(const EvaluationSummary& summary);

// JSON with the same content (percentages as null for empty sets). Creates
// missing parent directories; throws posesynth::Error when the file cannot be
// written.
// With bop19 (posesynth_eval --targets), its recalls and AR under "bop19".
void WriteSummaryJson(const std::string& path, const EvaluationSummary& summary,
                      const Bop19Score* bop19 = nullptr);

}  // namespace posesynth

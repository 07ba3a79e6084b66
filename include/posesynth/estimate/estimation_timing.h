#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "posesynth/estimate/dataset_estimation.h"

namespace posesynth {

// One per-estimate quantity over a run's estimates: its median and 90th
// percentile (Quantile: interpolated between order statistics) and its total.
struct StageStatistics {
  double median = 0.0;
  double p90 = 0.0;
  double total = 0.0;
};

// What a run's estimates cost, stage by stage (EstimateStats), over the
// instances that got an estimate. forest_s is per image: its median and
// p90 are over the estimates (each carries its frame's), its total counts
// each frame once; total_s is an estimate's forest plus its own stages.
struct EstimationTimingSummary {
  int64_t estimates = 0;
  StageStatistics forest_s;
  StageStatistics hypotheses_s;
  StageStatistics scoring_s;
  StageStatistics refinement_s;
  StageStatistics total_s;
  StageStatistics energy_evaluations;
  StageStatistics renders;
};

EstimationTimingSummary SummarizeTiming(
    const std::vector<InstanceEstimate>& instances);

// The summary as the programs print it: one row per stage, milliseconds,
// median, p90 and total.
std::string TimingTable(const EstimationTimingSummary& summary);

// One line per estimate: ids, its energy, the seconds of each stage and its
// costs, under the header
//   scene_id,im_id,obj_id,energy,forest_s,hypotheses_s,scoring_s,
//   refinement_s,hypothesis_attempts,energy_evaluations,renders,
//   search_evaluations,search_renders
std::string TimingCsv(const std::vector<InstanceEstimate>& instances);

}  // namespace posesynth

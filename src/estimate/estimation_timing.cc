#include "posesynth/estimate/estimation_timing.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <set>
#include <sstream>
#include <utility>

#include "posesynth/core/quantile.h"

namespace posesynth {
namespace {

StageStatistics Statistics(std::vector<double> values) {
  StageStatistics statistics;
  if (values.empty()) return statistics;
  statistics.median = Quantile(values, 0.5);
  statistics.p90 = Quantile(values, 0.9);
  for (const double value : values) statistics.total += value;
  return statistics;
}

// The values of `value` over the instances with an estimate.
std::vector<double> Over(
    const std::vector<InstanceEstimate>& instances,
    const std::function<double(const InstanceEstimate&)>& value) {
  std::vector<double> values;
  for (const InstanceEstimate& instance : instances) {
    if (instance.estimated) values.push_back(value(instance));
  }
  return values;
}

}  // namespace

EstimationTimingSummary SummarizeTiming(
    const std::vector<InstanceEstimate>& instances) {
  EstimationTimingSummary summary;
  summary.estimates =
      std::count_if(instances.begin(), instances.end(),
                    [](const InstanceEstimate& i) { return i.estimated; });
  summary.forest_s =
      Statistics(Over(instances, [](const auto& i) { return i.forest_s; }));
  // The forest runs once per image, however many estimates it serves.
  summary.forest_s.total = 0.0;
  std::set<std::pair<int, int>> images;
  for (const InstanceEstimate& instance : instances) {
    if (instance.estimated &&
        images.insert({instance.result.scene_id, instance.result.im_id})
            .second) {
      summary.forest_s.total += instance.forest_s;
    }
  }
  summary.hypotheses_s = Statistics(
      Over(instances, [](const auto& i) { return i.stats.hypotheses_s; }));
  summary.scoring_s = Statistics(
      Over(instances, [](const auto& i) { return i.stats.scoring_s; }));
  summary.refinement_s = Statistics(
      Over(instances, [](const auto& i) { return i.stats.refinement_s; }));
  summary.total_s = Statistics(Over(
      instances, [](const auto& i) { return i.forest_s + i.stats.total_s(); }));
  summary.energy_evaluations = Statistics(Over(instances, [](const auto& i) {
    return static_cast<double>(i.stats.energy_evaluations);
  }));
  summary.renders = Statistics(Over(instances, [](const auto& i) {
    return static_cast<double>(i.stats.renders);
  }));
  return summary;
}

std::string TimingTable(const EstimationTimingSummary& summary) {
  std::string table;
  char line[128];
  std::snprintf(line, sizeof(line), "%-26s %10s %10s %12s\n", "per estimate",
                "median", "p90", "total");
  table += line;
  const auto row = [&](const char* name, const StageStatistics& s,
                       double scale) {
    std::snprintf(line, sizeof(line), "%-26s %10.1f %10.1f %12.1f\n", name,
                  scale * s.median, scale * s.p90, scale * s.total);
    table += line;
  };
  row("forest (ms, per image)", summary.forest_s, 1e3);
  row("hypotheses (ms)", summary.hypotheses_s, 1e3);
  row("scoring (ms)", summary.scoring_s, 1e3);
  row("refinement (ms)", summary.refinement_s, 1e3);
  row("total (ms)", summary.total_s, 1e3);
  row("energy evaluations", summary.energy_evaluations, 1.0);
  row("renders", summary.renders, 1.0);
  return table;
}

std::string TimingCsv(const std::vector<InstanceEstimate>& instances) {
  std::ostringstream csv;
  csv << "scene_id,im_id,obj_id,energy,forest_s,hypotheses_s,scoring_s,"
         "refinement_s,hypothesis_attempts,energy_evaluations,renders,"
         "search_evaluations,search_renders\n";
  for (const InstanceEstimate& i : instances) {
    if (!i.estimated) continue;
    const EstimateStats& s = i.stats;
    csv << i.result.scene_id << ',' << i.result.im_id << ',' << i.result.obj_id
        << ',' << -i.result.score << ',' << i.forest_s << ',' << s.hypotheses_s
        << ',' << s.scoring_s << ',' << s.refinement_s << ','
        << s.hypothesis_attempts << ',' << s.energy_evaluations << ','
        << s.renders << ',' << s.search_evaluations << ',' << s.search_renders
        << '\n';
  }
  return csv.str();
}

}  // namespace posesynth

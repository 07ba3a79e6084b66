#include "posesynth/estimate/ablation_summary.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include "posesynth/core/error.h"
#include "posesynth/core/quantile.h"

namespace posesynth {

namespace {

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::set<int> Objects(const std::vector<AblationRow>& rows) {
  std::set<int> objects;
  for (const AblationRow& row : rows)
    for (const auto& [obj_id, percent] : row.percent_correct)
      objects.insert(obj_id);
  return objects;
}

}  // namespace

std::vector<AblationRow> SummariseAblation(
    const std::vector<AblationRecord>& records,
    const std::vector<std::string>& schemes) {
  std::vector<AblationRow> rows;
  for (const std::string& scheme : schemes) {
    AblationRow row;
    row.scheme = scheme;
    std::map<int, std::pair<int, int>> correct_of_total;
    std::vector<double> seconds;
    for (const AblationRecord& r : records) {
      if (r.scheme != scheme) continue;
      ++row.instances;
      auto& [correct, total] = correct_of_total[r.obj_id];
      ++total;
      correct += r.correct;
      row.mean_rotation_error_deg += r.rotation_error_deg;
      row.mean_translation_error_mm += r.translation_error_mm;
      row.mean_energy_evaluations += static_cast<double>(r.energy_evaluations);
      seconds.push_back(r.seconds);
      if (!r.correct) {
        ++row.wrong;
        if (r.truth_energy < r.estimate_energy)
          ++row.optimiser_failures;
        else
          ++row.energy_failures;
      }
    }
    if (row.instances == 0)
      throw Error("ablation: scheme '" + scheme + "' has no records");
    row.mean_rotation_error_deg /= row.instances;
    row.mean_translation_error_mm /= row.instances;
    row.mean_energy_evaluations /= row.instances;
    row.median_seconds = Quantile(seconds, 0.5);
    for (const auto& [obj_id, counts] : correct_of_total) {
      row.percent_correct[obj_id] = 100.0 * counts.first / counts.second;
      row.mean_percent_correct += row.percent_correct[obj_id];
    }
    row.mean_percent_correct /= correct_of_total.size();
    rows.push_back(row);
  }
  for (const AblationRecord& r : records) {
    if (std::find(schemes.begin(), schemes.end(), r.scheme) == schemes.end())
      throw Error("ablation: record of unknown scheme '" + r.scheme + "'");
  }
  return rows;
}

std::string AblationTable(const std::vector<AblationRow>& rows) {
  const std::set<int> objects = Objects(rows);
  std::ostringstream out;
  char cell[64];
  std::snprintf(cell, sizeof(cell), "%-14s", "scheme");
  out << cell;
  for (const int obj_id : objects) {
    std::snprintf(cell, sizeof(cell), " %6s",
                  ("obj" + std::to_string(obj_id)).c_str());
    out << cell;
  }
  out << "   mean  rot_deg  trans_mm  med_s   evals  wrong  optim  energy"
         "  optim%\n";
  for (const AblationRow& row : rows) {
    std::snprintf(cell, sizeof(cell), "%-14s", row.scheme.c_str());
    out << cell;
    for (const int obj_id : objects) {
      const auto it = row.percent_correct.find(obj_id);
      out << (it == row.percent_correct.end() ? std::string("      -")
                                              : Format(" %6.1f", it->second));
    }
    out << Format(" %6.1f", row.mean_percent_correct)
        << Format(" %8.2f", row.mean_rotation_error_deg)
        << Format(" %9.1f", row.mean_translation_error_mm)
        << Format(" %6.2f", row.median_seconds)
        << Format(" %7.0f", row.mean_energy_evaluations)
        << Format(" %6.0f", row.wrong)
        << Format(" %6.0f", row.optimiser_failures)
        << Format(" %7.0f", row.energy_failures)
        << (row.wrong == 0
                ? std::string("       -")
                : Format(" %7.1f", 100.0 * row.optimiser_failures / row.wrong))
        << "\n";
  }
  out << "(percent correct: ADD/ADD-S < 10% diameter; evals: energy "
         "evaluations per instance; optim: wrong with E(gt) < E(estimate), "
         "energy: the other wrong ones)\n";
  return out.str();
}

std::string AblationCsv(const std::vector<AblationRow>& rows) {
  const std::set<int> objects = Objects(rows);
  std::ostringstream out;
  out << "scheme";
  for (const int obj_id : objects) out << ",percent_correct_obj" << obj_id;
  out << ",mean_percent_correct,mean_rotation_error_deg,mean_translation_"
         "error_mm,median_seconds,mean_energy_evaluations,instances,wrong,"
         "optimiser_failures,energy_failures\n";
  for (const AblationRow& row : rows) {
    out << row.scheme;
    for (const int obj_id : objects) {
      const auto it = row.percent_correct.find(obj_id);
      out << ",";
      if (it != row.percent_correct.end()) out << it->second;
    }
    out << "," << row.mean_percent_correct << "," << row.mean_rotation_error_deg
        << "," << row.mean_translation_error_mm << "," << row.median_seconds
        << "," << row.mean_energy_evaluations << "," << row.instances << ","
        << row.wrong << "," << row.optimiser_failures << ","
        << row.energy_failures << "\n";
  }
  return out.str();
}

std::string AblationJson(const std::vector<AblationRow>& rows) {
  std::ostringstream out;
  out.precision(10);
  out << "[\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const AblationRow& row = rows[i];
    out << "  {\"scheme\": \"" << row.scheme << "\", \"percent_correct\": {";
    bool first = true;
    for (const auto& [obj_id, percent] : row.percent_correct) {
      out << (first ? "" : ", ") << "\"" << obj_id << "\": " << percent;
      first = false;
    }
    out << "}, \"mean_percent_correct\": " << row.mean_percent_correct
        << ", \"mean_rotation_error_deg\": " << row.mean_rotation_error_deg
        << ", \"mean_translation_error_mm\": " << row.mean_translation_error_mm
        << ", \"median_seconds\": " << row.median_seconds
        << ", \"mean_energy_evaluations\": " << row.mean_energy_evaluations
        << ", \"instances\": " << row.instances << ", \"wrong\": " << row.wrong
        << ", \"optimiser_failures\": " << row.optimiser_failures
        << ", \"energy_failures\": " << row.energy_failures << "}"
        << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  out << "]\n";
  return out.str();
}

std::string AblationRecordsCsv(const std::vector<AblationRecord>& records) {
  std::ostringstream csv;
  csv << "scheme,obj_id,correct,rotation_error_deg,translation_error_mm,"
         "seconds,energy_evaluations,estimate_energy,truth_energy\n";
  csv.precision(10);
  for (const AblationRecord& r : records) {
    csv << r.scheme << "," << r.obj_id << "," << r.correct << ","
        << r.rotation_error_deg << "," << r.translation_error_mm << ","
        << r.seconds << "," << r.energy_evaluations << "," << r.estimate_energy
        << "," << r.truth_energy << "\n";
  }
  return csv.str();
}

}  // namespace posesynth

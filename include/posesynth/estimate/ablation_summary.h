#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace posesynth {

// One refinement scheme's estimate for one object instance, as
// posesynth_ablate records it.
struct AblationRecord {
  std::string scheme;
  int obj_id = 0;
  bool correct = false;  // ADD (ADD-S) < 10% of the diameter
  double rotation_error_deg = 0.0;
  double translation_error_mm = 0.0;
  double seconds = 0.0;            // hypotheses, scoring and the scheme
  int64_t energy_evaluations = 0;  // all stages
  double estimate_energy = 0.0;    // E(estimate)
  double truth_energy = 0.0;       // E(ground truth)
};

// One scheme over all instances. The failure analysis of Krull et al. 2015,
// Sec. 5 ("Discussion of Failure Cases") as numbers: a wrong estimate with
//   E(ground truth) < E(estimate)   is a failure of the optimiser
// (a better pose of the energy exists), any other wrong estimate a failure
// of the energy; optimiser_failures + energy_failures = wrong.
struct AblationRow {
  std::string scheme;
  std::map<int, double> percent_correct;  // by obj_id
  double mean_percent_correct = 0.0;      // mean over objects
  double mean_rotation_error_deg = 0.0;
  double mean_translation_error_mm = 0.0;
  double median_seconds = 0.0;
  double mean_energy_evaluations = 0.0;
  int instances = 0;
  int wrong = 0;
  int optimiser_failures = 0;
  int energy_failures = 0;
};

// One row per scheme, in the order of `schemes`. Throws posesynth::Error
// when a record names a scheme not in `schemes` or a scheme has no records.
std::vector<AblationRow> SummariseAblation(
    const std::vector<AblationRecord>& records,
    const std::vector<std::string>& schemes);

// The rows as an aligned text table, as CSV (one line per scheme, one
// column per object) and as JSON.
std::string AblationTable(const std::vector<AblationRow>& rows);
std::string AblationCsv(const std::vector<AblationRow>& rows);
std::string AblationJson(const std::vector<AblationRow>& rows);

// The records as CSV, one line per record in order, under the header
//   scheme,obj_id,correct,rotation_error_deg,translation_error_mm,seconds,
//   energy_evaluations,estimate_energy,truth_energy
std::string AblationRecordsCsv(const std::vector<AblationRecord>& records);

}  // namespace posesynth

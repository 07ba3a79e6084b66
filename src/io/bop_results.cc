#include "posesynth/io/bop_results.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bop_pose.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {

const char kBopResultsHeader[] = "scene_id,im_id,obj_id,score,R,t,time";

namespace {

// The shortest decimal text that reads back as the same double.
std::string Shortest(double value) {
  char text[64];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.push_back("");
  return parts;
}

double ParseNumber(const std::string& text, const std::string& column,
                   const std::string& where) {
  const size_t begin = text.find_first_not_of(" \t");
  const size_t end = text.find_last_not_of(" \t");
  double value = 0.0;
  if (begin == std::string::npos) {
    throw Error(where + ": column '" + column + "' is empty");
  }
  const char* first = text.data() + begin;
  const char* last = text.data() + end + 1;
  const auto result = std::from_chars(first, last, value);
  if (result.ec != std::errc() || result.ptr != last) {
    throw Error(where + ": column '" + column + "' has '" + text +
                "', expected a number");
  }
  if (!std::isfinite(value)) {
    throw Error(where + ": column '" + column + "' is not finite ('" + text +
                "')");
  }
  return value;
}

int ParseInteger(const std::string& text, const std::string& column,
                 const std::string& where) {
  const double value = ParseNumber(text, column, where);
  if (value != std::floor(value) || std::abs(value) > 2147483647.0) {
    throw Error(where + ": column '" + column + "' has '" + text +
                "', expected an integer");
  }
  return static_cast<int>(value);
}

template <size_t N>
std::array<double, N> ParseVector(const std::string& text,
                                  const std::string& column,
                                  const std::string& where) {
  std::vector<std::string> parts;
  std::istringstream stream(text);
  std::string part;
  while (stream >> part) parts.push_back(part);
  if (parts.size() != N) {
    throw Error(where + ": column '" + column + "' has " +
                std::to_string(parts.size()) + " values, expected " +
                std::to_string(N));
  }
  std::array<double, N> values;
  for (size_t i = 0; i < N; ++i)
    values[i] = ParseNumber(parts[i], column, where);
  return values;
}

}  // namespace

std::vector<PoseEstimate> ReadBopResults(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw Error(path + ": results file missing");
  }
  std::ifstream file(path);
  if (!file) throw Error(path + ": results file cannot be opened");
  std::vector<PoseEstimate> estimates;
  std::string line;
  int line_number = 0;
  while (std::getline(file, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line_number == 1 && line == kBopResultsHeader) continue;
    const std::string where = path + ":" + std::to_string(line_number);
    const std::vector<std::string> columns = Split(line, ',');
    if (columns.size() != 7) {
      throw Error(where + ": " + std::to_string(columns.size()) +
                  " columns, expected 7 (" + kBopResultsHeader + ")");
    }
    PoseEstimate estimate;
    estimate.scene_id = ParseInteger(columns[0], "scene_id", where);
    estimate.im_id = ParseInteger(columns[1], "im_id", where);
    estimate.obj_id = ParseInteger(columns[2], "obj_id", where);
    estimate.score = ParseNumber(columns[3], "score", where);
    const auto rotation = ParseVector<9>(columns[4], "R", where);
    const auto translation = ParseVector<3>(columns[5], "t", where);
    estimate.time_s = ParseNumber(columns[6], "time", where);
    estimate.pose = PoseFromBopFile(rotation, translation, "R", where);
    estimates.push_back(estimate);
  }
  if (file.bad()) throw Error(path + ": reading failed");
  return estimates;
}

std::string FormatBopResultsRow(const PoseEstimate& estimate) {
  std::string row = std::to_string(estimate.scene_id) + "," +
                    std::to_string(estimate.im_id) + "," +
                    std::to_string(estimate.obj_id) + "," +
                    Shortest(estimate.score) + ",";
  const auto rotation = estimate.pose.BopRotation();
  for (size_t i = 0; i < rotation.size(); ++i) {
    row += (i == 0 ? "" : " ") + Shortest(rotation[i]);
  }
  row += ",";
  const auto translation = estimate.pose.BopTranslationMm();
  for (size_t i = 0; i < translation.size(); ++i) {
    row += (i == 0 ? "" : " ") + Shortest(translation[i]);
  }
  row += "," + Shortest(estimate.time_s);
  return row;
}

void WriteBopResults(const std::string& path,
                     const std::vector<PoseEstimate>& estimates) {
  std::string text = std::string(kBopResultsHeader) + "\n";
  for (const PoseEstimate& estimate : estimates) {
    text += FormatBopResultsRow(estimate) + "\n";
  }
  WriteFileAtomically(path, text);
}

}  // namespace posesynth

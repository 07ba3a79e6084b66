#include "posesynth/bundle/validation_summary.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "posesynth/core/error.h"

namespace posesynth {

ValidationCount ReadValidationCount(const std::string& summary_json_path) {
  std::ifstream in(summary_json_path);
  if (!in) throw Error(summary_json_path + ": missing or unreadable");
  try {
    nlohmann::json json;
    in >> json;
    const nlohmann::json& all = json.at("all_instances");
    ValidationCount count;
    count.num_correct = all.at("num_correct").get<int>();
    count.num_instances = all.at("num_instances").get<int>();
    count.percent_correct =
        count.num_instances > 0
            ? 100.0 * count.num_correct / count.num_instances
            : 0.0;
    return count;
  } catch (const nlohmann::json::exception& error) {
    throw Error(summary_json_path + ": no all_instances count (" +
                error.what() + ")");
  }
}

}  // namespace posesynth

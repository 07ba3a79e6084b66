#include "posesynth/io/bop_targets.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {

std::vector<BopTarget> ReadBopTargets(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": targets file missing or unreadable");
  nlohmann::json json;
  try {
    in >> json;
  } catch (const nlohmann::json::exception& error) {
    throw Error(path + ": not valid JSON (" + error.what() + ")");
  }
  if (!json.is_array()) throw Error(path + ": expected a list of targets");
  std::vector<BopTarget> targets;
  std::set<std::tuple<int, int, int>> seen;
  for (size_t i = 0; i < json.size(); ++i) {
    const std::string where = path + ": target " + std::to_string(i);
    const nlohmann::json& entry = json[i];
    BopTarget target;
    for (const auto& [key, value] :
         {std::pair<const char*, int*>{"scene_id", &target.scene_id},
          {"im_id", &target.im_id},
          {"obj_id", &target.obj_id},
          {"inst_count", &target.inst_count}}) {
      if (!entry.is_object() || !entry.contains(key)) {
        throw Error(where + ": key '" + key + "' missing");
      }
      if (!entry[key].is_number_integer() || entry[key].get<int64_t>() < 0) {
        throw Error(where + ": '" + key + "' is " + entry[key].dump() +
                    ", expected a non-negative integer");
      }
      *value = entry[key].get<int>();
    }
    if (!seen.insert({target.scene_id, target.im_id, target.obj_id}).second) {
      throw Error(where + ": scene " + std::to_string(target.scene_id) +
                  " image " + std::to_string(target.im_id) + " object " +
                  std::to_string(target.obj_id) + " is listed twice");
    }
    targets.push_back(target);
  }
  return targets;
}

void WriteBopTargets(const std::string& path,
                     const std::vector<BopTarget>& targets) {
  nlohmann::json json = nlohmann::json::array();
  for (const BopTarget& target : targets) {
    json.push_back({{"im_id", target.im_id},
                    {"inst_count", target.inst_count},
                    {"obj_id", target.obj_id},
                    {"scene_id", target.scene_id}});
  }
  WriteFileAtomically(path, json.dump(1) + "\n");
}

}  // namespace posesynth

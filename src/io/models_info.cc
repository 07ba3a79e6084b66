#include "posesynth/io/models_info.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "bop_pose.h"
#include "json_fields.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;
namespace jf = json_fields;

// A discrete symmetry: the 4x4 row-major matrix [R t; 0 0 0 1] of the file,
// t in mm. The last row must be (0, 0, 0, 1).
Pose DiscreteSymmetry(const json& value, const std::string& where) {
  const auto m = jf::Numbers<16>(value, "symmetries_discrete", where);
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0) {
    throw Error(where + ": 'symmetries_discrete' matrix has last row (" +
                std::to_string(m[12]) + ", " + std::to_string(m[13]) + ", " +
                std::to_string(m[14]) + ", " + std::to_string(m[15]) +
                "), expected (0, 0, 0, 1)");
  }
  return PoseFromBopFile(
      {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]},
      {m[3], m[7], m[11]}, "symmetries_discrete", where);
}

ContinuousSymmetry ContinuousSymmetryOf(const json& value,
                                        const std::string& where) {
  const auto axis = jf::NumberArray<3>(value, "axis", where);
  const auto offset = jf::NumberArray<3>(value, "offset", where);
  ContinuousSymmetry symmetry;
  symmetry.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
  const double norm = symmetry.axis.norm();
  if (norm == 0.0) {
    throw Error(where + ": 'symmetries_continuous' axis is zero");
  }
  symmetry.axis /= norm;
  symmetry.offset_mm = Eigen::Vector3d(offset[0], offset[1], offset[2]);
  return symmetry;
}

const json& ListField(const json& entry, const std::string& key,
                      const std::string& where) {
  const json& list = jf::Field(entry, key, where);
  if (!list.is_array()) {
    throw Error(where + ": '" + key + "' is " + std::string(list.type_name()) +
                ", expected a list");
  }
  return list;
}

}  // namespace

ModelsInfo ReadModelsInfo(const std::string& path) {
  const json root = jf::ReadObject(path);
  ModelsInfo models_info;
  for (const auto& item : root.items()) {
    // Not a structured binding: C++17 lets no lambda capture one (clang
    // refuses, gcc accepts).
    const std::string& key = item.key();
    const json& entry = item.value();
    size_t end = 0;
    int obj_id = -1;
    try {
      obj_id = std::stoi(key, &end);
    } catch (const std::exception&) {
      end = 0;
    }
    if (end == 0 || end != key.size() || obj_id < 0) {
      throw Error(path + ": object id '" + key +
                  "' is not a non-negative integer");
    }
    const std::string where = path + ": object " + std::to_string(obj_id);
    ModelInfo info;
    const auto number = [&](const char* name) {
      return jf::Number(jf::Field(entry, name, where), name, where);
    };
    info.diameter_mm = number("diameter");
    if (info.diameter_mm <= 0.0) {
      throw Error(where + ": 'diameter' is " +
                  std::to_string(info.diameter_mm) + ", expected > 0");
    }
    info.min_mm =
        Eigen::Vector3d(number("min_x"), number("min_y"), number("min_z"));
    info.size_mm =
        Eigen::Vector3d(number("size_x"), number("size_y"), number("size_z"));
    if (entry.contains("symmetries_discrete")) {
      for (const json& matrix :
           ListField(entry, "symmetries_discrete", where)) {
        info.symmetries_discrete.push_back(DiscreteSymmetry(matrix, where));
      }
    }
    if (entry.contains("symmetries_continuous")) {
      for (const json& symmetry :
           ListField(entry, "symmetries_continuous", where)) {
        info.symmetries_continuous.push_back(
            ContinuousSymmetryOf(symmetry, where));
      }
    }
    models_info[obj_id] = info;
  }
  return models_info;
}

void WriteModelsInfo(const std::string& path, const ModelsInfo& models_info) {
  std::string text = "{";
  bool first = true;
  for (const auto& [obj_id, info] : models_info) {
    ordered_json entry;
    entry["diameter"] = info.diameter_mm;
    entry["min_x"] = info.min_mm.x();
    entry["min_y"] = info.min_mm.y();
    entry["min_z"] = info.min_mm.z();
    entry["size_x"] = info.size_mm.x();
    entry["size_y"] = info.size_mm.y();
    entry["size_z"] = info.size_mm.z();
    if (!info.symmetries_discrete.empty()) {
      ordered_json list = ordered_json::array();
      for (const Pose& symmetry : info.symmetries_discrete) {
        const Eigen::Matrix3d& r = symmetry.rotation();
        const Eigen::Vector3d& t = symmetry.translation_mm();
        list.push_back({r(0, 0), r(0, 1), r(0, 2), t.x(), r(1, 0), r(1, 1),
                        r(1, 2), t.y(), r(2, 0), r(2, 1), r(2, 2), t.z(), 0.0,
                        0.0, 0.0, 1.0});
      }
      entry["symmetries_discrete"] = list;
    }
    if (!info.symmetries_continuous.empty()) {
      ordered_json list = ordered_json::array();
      for (const ContinuousSymmetry& symmetry : info.symmetries_continuous) {
        ordered_json item;
        item["axis"] = {symmetry.axis.x(), symmetry.axis.y(),
                        symmetry.axis.z()};
        item["offset"] = {symmetry.offset_mm.x(), symmetry.offset_mm.y(),
                          symmetry.offset_mm.z()};
        list.push_back(item);
      }
      entry["symmetries_continuous"] = list;
    }
    text += first ? "\n  " : ",\n  ";
    first = false;
    text += json(std::to_string(obj_id)).dump() + ": " + entry.dump();
  }
  text += "\n}\n";
  json_fields::WriteText(path, text);
}

}  // namespace posesynth

#include "posesynth/io/bop_scene.h"

#include <nlohmann/json.hpp>

#include "bop_pose.h"
#include "json_fields.h"
#include "posesynth/core/error.h"

namespace posesynth {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;
namespace jf = json_fields;

// The per-image records of a BOP scene file: key (image id) -> value.
template <typename Record, typename ParseRecord>
std::map<int, Record> ReadPerImage(const std::string& path,
                                   ParseRecord parse_record) {
  const json root = jf::ReadObject(path);
  std::map<int, Record> records;
  for (const auto& [key, value] : root.items()) {
    const int im_id = jf::ParseImageId(key, path);
    records[im_id] = parse_record(value, im_id);
  }
  return records;
}

// The instances of one image: a JSON array of objects.
const json& InstanceArray(const json& value, const std::string& path,
                          int im_id) {
  if (!value.is_array()) {
    throw Error(jf::Where(path, im_id) + ": is " +
                std::string(value.type_name()) +
                ", expected an array of instances");
  }
  return value;
}

// One line per image, as the BOP toolkit writes them, image ids ascending.
template <typename Records, typename RecordToJson>
std::string PerImageText(const Records& records, RecordToJson to_json) {
  std::string text = "{";
  bool first = true;
  for (const auto& [im_id, record] : records) {
    text += first ? "\n  " : ",\n  ";
    first = false;
    text += json(std::to_string(im_id)).dump() + ": " + to_json(record).dump();
  }
  text += "\n}\n";
  return text;
}

}  // namespace

SceneGroundTruth ReadSceneGroundTruth(const std::string& path) {
  return ReadPerImage<std::vector<GroundTruthInstance>>(
      path, [&path](const json& value, int im_id) {
        std::vector<GroundTruthInstance> instances;
        const json& array = InstanceArray(value, path, im_id);
        for (size_t i = 0; i < array.size(); ++i) {
          const std::string where = jf::Where(path, im_id, static_cast<int>(i));
          GroundTruthInstance instance;
          instance.obj_id = jf::Integer(jf::Field(array[i], "obj_id", where),
                                        "obj_id", where);
          const auto rotation =
              jf::NumberArray<9>(array[i], "cam_R_m2c", where);
          const auto translation =
              jf::NumberArray<3>(array[i], "cam_t_m2c", where);
          instance.pose =
              PoseFromBopFile(rotation, translation, "cam_R_m2c", where);
          instances.push_back(instance);
        }
        return instances;
      });
}

void WriteSceneGroundTruth(const std::string& path,
                           const SceneGroundTruth& gt) {
  jf::WriteText(path, PerImageText(gt, [](const auto& instances) {
                  ordered_json array = ordered_json::array();
                  for (const GroundTruthInstance& instance : instances) {
                    ordered_json entry;
                    entry["cam_R_m2c"] = instance.pose.BopRotation();
                    entry["cam_t_m2c"] = instance.pose.BopTranslationMm();
                    entry["obj_id"] = instance.obj_id;
                    array.push_back(entry);
                  }
                  return array;
                }));
}

SceneCameras ReadSceneCameras(const std::string& path) {
  return ReadPerImage<CameraRecord>(
      path, [&path](const json& value, int im_id) {
        const std::string where = jf::Where(path, im_id);
        CameraRecord record;
        record.cam_K = jf::NumberArray<9>(value, "cam_K", where);
        record.depth_scale = jf::Number(jf::Field(value, "depth_scale", where),
                                        "depth_scale", where);
        if (record.depth_scale <= 0.0) {
          throw Error(where + ": 'depth_scale' is " +
                      std::to_string(record.depth_scale) + ", expected > 0");
        }
        if (record.cam_K[0] <= 0.0 || record.cam_K[4] <= 0.0) {
          throw Error(where + ": 'cam_K' has non-positive focal lengths");
        }
        return record;
      });
}

void WriteSceneCameras(const std::string& path, const SceneCameras& cameras) {
  jf::WriteText(path, PerImageText(cameras, [](const CameraRecord& record) {
                  ordered_json entry;
                  entry["cam_K"] = record.cam_K;
                  entry["depth_scale"] = record.depth_scale;
                  return entry;
                }));
}

SceneGroundTruthInfo ReadSceneGroundTruthInfo(const std::string& path) {
  return ReadPerImage<std::vector<InstanceInfo>>(
      path, [&path](const json& value, int im_id) {
        std::vector<InstanceInfo> infos;
        const json& array = InstanceArray(value, path, im_id);
        for (size_t i = 0; i < array.size(); ++i) {
          const std::string where = jf::Where(path, im_id, static_cast<int>(i));
          const json& entry = array[i];
          InstanceInfo info;
          info.bbox_obj = jf::IntegerArray<4>(entry, "bbox_obj", where);
          info.bbox_visib = jf::IntegerArray<4>(entry, "bbox_visib", where);
          const auto integer = [&](const char* key) {
            return jf::Integer(jf::Field(entry, key, where), key, where);
          };
          info.px_count_all = integer("px_count_all");
          info.px_count_valid = integer("px_count_valid");
          info.px_count_visib = integer("px_count_visib");
          info.visib_fract = jf::Number(jf::Field(entry, "visib_fract", where),
                                        "visib_fract", where);
          if (info.visib_fract < 0.0 || info.visib_fract > 1.0) {
            throw Error(where + ": 'visib_fract' is " +
                        std::to_string(info.visib_fract) +
                        ", expected a value in [0, 1]");
          }
          infos.push_back(info);
        }
        return infos;
      });
}

void WriteSceneGroundTruthInfo(const std::string& path,
                               const SceneGroundTruthInfo& info) {
  jf::WriteText(path, PerImageText(info, [](const auto& infos) {
                  ordered_json array = ordered_json::array();
                  for (const InstanceInfo& instance : infos) {
                    ordered_json entry;
                    entry["bbox_obj"] = instance.bbox_obj;
                    entry["bbox_visib"] = instance.bbox_visib;
                    entry["px_count_all"] = instance.px_count_all;
                    entry["px_count_valid"] = instance.px_count_valid;
                    entry["px_count_visib"] = instance.px_count_visib;
                    entry["visib_fract"] = instance.visib_fract;
                    array.push_back(entry);
                  }
                  return array;
                }));
}

}  // namespace posesynth

#include "posesynth/io/bop_camera.h"

#include <nlohmann/json.hpp>

#include "json_fields.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"

namespace posesynth {

namespace jf = json_fields;

DatasetCamera ReadCameraJson(const std::string& path) {
  const nlohmann::json json = jf::ReadObject(path);
  const auto number = [&](const char* key) {
    return jf::Number(jf::Field(json, key, path), key, path);
  };
  const auto integer = [&](const char* key) {
    return jf::Integer(jf::Field(json, key, path), key, path);
  };
  const double fx = number("fx"), fy = number("fy");
  const double cx = number("cx"), cy = number("cy");
  const int width = integer("width"), height = integer("height");
  DatasetCamera camera;
  try {
    camera.camera = Camera(fx, fy, cx, cy, width, height);
  } catch (const Error& error) {
    throw Error(path + ": " + error.what());
  }
  camera.depth_scale = number("depth_scale");
  return camera;
}

void WriteCameraJson(const std::string& path, const Camera& camera,
                     double depth_scale) {
  nlohmann::json json;
  json["cx"] = camera.cx();
  json["cy"] = camera.cy();
  json["fx"] = camera.fx();
  json["fy"] = camera.fy();
  json["width"] = camera.width();
  json["height"] = camera.height();
  json["depth_scale"] = depth_scale;
  WriteFileAtomically(path, json.dump(1) + "\n");
}

}  // namespace posesynth

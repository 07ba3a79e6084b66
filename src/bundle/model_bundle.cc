#include "posesynth/bundle/model_bundle.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/comma_list.h"
#include "posesynth/core/error.h"
#include "posesynth/estimate/ceres_refinement.h"
#include "posesynth/io/flagfile.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The settings whose values name files of the bundle.
const std::vector<std::string>& PathSettings() {
  static const std::vector<std::string> names = {"forest", "cnn_weights"};
  return names;
}

template <typename T>
T Get(const json& object, const std::string& key, const std::string& path) {
  if (!object.is_object() || !object.contains(key)) {
    throw Error(path + ": key '" + key + "' missing");
  }
  try {
    return object.at(key).get<T>();
  } catch (const json::exception& error) {
    throw Error(path + ": key '" + key + "': " + error.what());
  }
}

// The settings of a bundle's flagfile, each line as the programs read it
// (ParseFlagfileLine). A bundle is one folder, so its flagfile may not read
// another (--flagfile).
std::vector<FlagSetting> ReadSettings(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the bundle's flagfile");
  std::vector<FlagSetting> settings;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path + ":" + std::to_string(number) + ": ";
    std::optional<FlagSetting> setting = ParseFlagfileLine(line, where);
    if (!setting) continue;
    if (setting->name == "flagfile") {
      throw Error(where + "a bundle's flagfile may not read another ('" +
                  setting->line + "'): copy its settings in");
    }
    settings.push_back(std::move(*setting));
  }
  return settings;
}

void RequireFile(const std::string& path, const std::string& what,
                 const std::string& manifest) {
  if (!fs::is_regular_file(path)) {
    throw Error(path + ": " + what + " is missing (named by " + manifest + ")");
  }
}

}  // namespace

void WriteBundleManifest(const std::string& path,
                         const BundleManifest& manifest) {
  json root;
  root["format_version"] = manifest.format_version;
  root["commit"] = manifest.commit;
  root["budget"] = manifest.budget;
  json objects = json::array();
  for (const BundleObject& object : manifest.objects) {
    objects.push_back({{"obj_id", object.obj_id},
                       {"name", object.name},
                       {"diameter_mm", object.diameter_mm}});
  }
  root["objects"] = objects;
  root["files"] = {{"forest", manifest.forest_file},
                   {"cnn_weights", manifest.cnn_weight_files},
                   {"flagfile", manifest.flagfile},
                   {"models", "models"}};
  root["seeds"] = manifest.seeds;
  json stages = json::array();
  for (const StageRecord& stage : manifest.stages) {
    stages.push_back({{"name", stage.name},
                      {"command", stage.command},
                      {"wall_s", stage.wall_s},
                      {"peak_rss_mb", stage.peak_rss_mb}});
  }
  root["stages"] = stages;
  root["validation"] = {{"criterion", "ADD/ADD-S < 0.1 diameter"},
                        {"instances", manifest.validation_instances},
                        {"percent_correct", manifest.validation_percent}};
  WriteFileAtomically(path, root.dump(2) + "\n");
}

BundleManifest ReadBundleManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": missing or unreadable");
  json root;
  try {
    in >> root;
  } catch (const json::exception& error) {
    throw Error(path + ": not valid JSON (" + error.what() + ")");
  }
  BundleManifest manifest;
  manifest.format_version = Get<int>(root, "format_version", path);
  if (manifest.format_version > kBundleFormatVersion) {
    throw Error(path + ": bundle format version " +
                std::to_string(manifest.format_version) +
                " is newer than this posesynth reads (" +
                std::to_string(kBundleFormatVersion) +
                "): update posesynth or remake the bundle");
  }
  if (manifest.format_version < 1) {
    throw Error(path + ": bundle format version " +
                std::to_string(manifest.format_version) + " is not valid");
  }
  manifest.commit = root.value("commit", "");
  manifest.budget = root.value("budget", "");
  for (const json& object : Get<json>(root, "objects", path)) {
    BundleObject entry;
    entry.obj_id = Get<int>(object, "obj_id", path);
    entry.name = object.value("name", "");
    entry.diameter_mm = Get<double>(object, "diameter_mm", path);
    manifest.objects.push_back(entry);
  }
  if (manifest.objects.empty()) throw Error(path + ": lists no object");
  const json files = Get<json>(root, "files", path);
  manifest.forest_file = Get<std::string>(files, "forest", path);
  manifest.cnn_weight_files =
      files.value("cnn_weights", std::vector<std::string>());
  manifest.flagfile = Get<std::string>(files, "flagfile", path);
  manifest.seeds = root.value("seeds", std::map<std::string, uint64_t>());
  for (const json& stage : root.value("stages", json::array())) {
    StageRecord record;
    record.name = stage.value("name", "");
    record.command = stage.value("command", "");
    record.wall_s = stage.value("wall_s", 0.0);
    record.peak_rss_mb = stage.value("peak_rss_mb", 0.0);
    manifest.stages.push_back(record);
  }
  if (root.contains("validation")) {
    const json& validation = root["validation"];
    manifest.validation_instances = validation.value("instances", 0);
    manifest.validation_percent =
        validation.value("percent_correct", std::map<std::string, double>());
  }
  return manifest;
}

bool ModelBundle::IsBundle(const std::string& dir) {
  return fs::is_regular_file(fs::path(dir) / "bundle.json");
}

ModelBundle ModelBundle::Load(const std::string& dir) {
  const std::string manifest_path = (fs::path(dir) / "bundle.json").string();
  if (!fs::is_directory(dir)) throw Error(dir + ": no such bundle folder");
  if (!IsBundle(dir)) {
    throw Error(dir + " is not a model bundle: " + manifest_path +
                " missing (posesynth_train_models makes bundles)");
  }
  ModelBundle bundle;
  std::error_code error;
  bundle.root_ = fs::absolute(dir, error).lexically_normal().string();
  if (error) bundle.root_ = dir;
  while (bundle.root_.size() > 1 && bundle.root_.back() == '/') {
    bundle.root_.pop_back();
  }
  bundle.manifest_ = ReadBundleManifest(manifest_path);
  const auto in_bundle = [&bundle](const std::string& file) {
    return (fs::path(bundle.root_) / file).string();
  };
  RequireFile(bundle.ForestPath(), "the forest", manifest_path);
  for (const std::string& weights : bundle.CnnWeightPaths()) {
    RequireFile(weights, "a network", manifest_path);
  }
  const std::string flagfile = in_bundle(bundle.manifest_.flagfile);
  RequireFile(flagfile, "the flagfile", manifest_path);
  RequireFile(in_bundle("models/models_info.json"), "models_info.json",
              manifest_path);
  for (const BundleObject& object : bundle.manifest_.objects) {
    char name[32];
    std::snprintf(name, sizeof(name), "models/obj_%06d.ply", object.obj_id);
    RequireFile(in_bundle(name),
                "the mesh of object " + std::to_string(object.obj_id),
                manifest_path);
  }
  for (const FlagSetting& setting : ReadSettings(flagfile)) {
    std::string value = setting.value;
    if (std::find(PathSettings().begin(), PathSettings().end(), setting.name) !=
        PathSettings().end()) {
      value.clear();
      for (const std::string& item : SplitCommas(setting.value)) {
        if (item.empty()) continue;
        if (!value.empty()) value += ",";
        value += fs::path(item).is_absolute() ? item : in_bundle(item);
      }
    }
    bundle.settings_.emplace_back(setting.name, value);
  }
  return bundle;
}

std::string ModelBundle::ForestPath() const {
  return (fs::path(root_) / manifest_.forest_file).string();
}

std::vector<std::string> ModelBundle::CnnWeightPaths() const {
  std::vector<std::string> paths;
  for (const std::string& file : manifest_.cnn_weight_files) {
    paths.push_back((fs::path(root_) / file).string());
  }
  return paths;
}

std::vector<int> ModelBundle::ObjectIds() const {
  std::vector<int> ids;
  for (const BundleObject& object : manifest_.objects) {
    ids.push_back(object.obj_id);
  }
  return ids;
}

void ModelBundle::RequireObjects(const std::vector<int>& obj_ids) const {
  const std::vector<int> known = ObjectIds();
  for (int obj_id : obj_ids) {
    if (std::find(known.begin(), known.end(), obj_id) == known.end()) {
      std::string list;
      for (int id : known)
        list += (list.empty() ? "" : ",") + std::to_string(id);
      throw Error(root_ + ": the bundle has no object " +
                  std::to_string(obj_id) + " (it has " + list + ")");
    }
  }
}

std::string ModelBundle::Setting(const std::string& name,
                                 const std::string& fallback) const {
  std::string value = fallback;
  for (const auto& [key, setting] : settings_) {
    if (key == name) value = setting;  // the last one counts, as in gflags
  }
  return value;
}

PoseEstimatorConfig ModelBundle::EstimatorConfig() const {
  PoseEstimatorConfig config;
  const auto integer = [this](const std::string& name, int* value) {
    *value = std::stoi(Setting(name, std::to_string(*value)));
  };
  const auto real = [this](const std::string& name, double* value) {
    std::ostringstream text;
    text.precision(17);
    text << *value;
    *value = std::stod(Setting(name, text.str()));
  };
  try {
    integer("num_hypotheses", &config.hypotheses.num_hypotheses);
    config.hypotheses.max_attempts =
        std::stoll(Setting("hypothesis_max_attempts",
                           std::to_string(config.hypotheses.max_attempts)));
    real("hypothesis_max_residual_diameters",
         &config.hypotheses.max_residual_diameters);
    real("hypothesis_radius_diameters",
         &config.hypotheses.sample_radius_diameters);
    integer("preemptive_keep", &config.hypotheses.preemptive.keep);
    integer("preemptive_samples", &config.hypotheses.preemptive.num_samples);
    real("preemptive_inlier_mm", &config.hypotheses.preemptive.inlier_mm);
    config.refinement_scheme = Setting("refinement", config.refinement_scheme);
    RefinementConfig& r = config.refinement;
    integer("inlier_num_refined", &r.inlier_num_refined);
    real("inlier_threshold_mm", &r.inlier_threshold_mm);
    integer("inlier_max_steps", &r.inlier_max_steps);
    integer("inlier_min_inliers", &r.inlier_min_inliers);
    integer("inlier_window_px", &r.inlier_window_px);
    integer("energy_max_triangles", &r.inlier_max_triangles);
    integer("ceres_max_iterations", &r.ceres.max_iterations);
    integer("ceres_max_energy_evaluations", &r.ceres.max_energy_evaluations);
    real("ceres_stencil_step_px", &r.ceres.stencil_step_px);
    integer("ceres_num_starts", &r.ceres_num_starts);
  } catch (const std::exception&) {
    throw Error(root_ + "/" + manifest_.flagfile +
                ": a setting of the estimator is not a number");
  }
  try {
    config.refinement.ceres.fixed_axes =
        ParseTangentAxes(Setting("ceres_fixed_axes", ""));
  } catch (const Error& error) {
    throw Error(root_ + "/" + manifest_.flagfile +
                ": --ceres_fixed_axes: " + error.what());
  }
  return config;
}

EnergyFactoryConfig ModelBundle::EnergyConfig() const {
  EnergyFactoryConfig config;
  BrachmannEnergyConfig& b = config.brachmann;
  try {
    const auto real = [this](const std::string& name, double value) {
      return std::stod(Setting(name, std::to_string(value)));
    };
    b.depth_weight = real("brachmann_depth_weight", b.depth_weight);
    b.coordinate_weight =
        real("brachmann_coordinate_weight", b.coordinate_weight);
    b.probability_weight =
        real("brachmann_probability_weight", b.probability_weight);
    b.depth_threshold_mm =
        real("brachmann_depth_threshold_mm", b.depth_threshold_mm);
    b.coordinate_threshold_mm =
        real("brachmann_coordinate_threshold_mm", b.coordinate_threshold_mm);
    b.min_probability = real("brachmann_min_probability", b.min_probability);
    b.window_px =
        std::stoi(Setting("brachmann_window_px", std::to_string(b.window_px)));
    b.max_triangles = std::stoi(
        Setting("energy_max_triangles", std::to_string(b.max_triangles)));
    config.consensus_weight = real("consensus_weight", config.consensus_weight);
    config.consensus.inlier_mm =
        real("consensus_inlier_mm", config.consensus.inlier_mm);
    config.consensus.stride_px = std::stoi(Setting(
        "consensus_stride_px", std::to_string(config.consensus.stride_px)));
  } catch (const std::exception&) {
    throw Error(root_ + "/" + manifest_.flagfile +
                ": a setting of the energy is not a number");
  }
  config.cnn.weights_path = Setting("cnn_weights", "");
  config.cnn.max_triangles = b.max_triangles;
  config.cnn.brachmann = b;
  return config;
}

}  // namespace posesynth

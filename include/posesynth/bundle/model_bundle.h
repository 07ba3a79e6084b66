#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "posesynth/energy/energy_factory.h"
#include "posesynth/estimate/pose_estimator.h"

namespace posesynth {

// The bundle layout this posesynth writes and the newest it reads.
inline constexpr int kBundleFormatVersion = 1;

// One object a bundle's forest knows.
struct BundleObject {
  int obj_id = 0;
  std::string name;  // the mesh file's stem, or BOP's obj_XXXXXX
  double diameter_mm = 0.0;
};

// How one stage of posesynth_train_models ran.
struct StageRecord {
  std::string name;
  std::string command;  // the program and its arguments, shell-quoted
  double wall_s = 0.0;
  double peak_rss_mb = 0.0;  // the child's maximum resident set
};

// bundle.json: what a bundle holds, how it was made and how well it did.
struct BundleManifest {
  int format_version = kBundleFormatVersion;
  std::string commit;  // posesynth's git commit that made it
  std::string budget;  // fast, default, paper, or "" when made by hand
  std::vector<BundleObject> objects;
  std::string forest_file;                    // relative to the bundle
  std::vector<std::string> cnn_weight_files;  // relative; may be empty
  std::string flagfile = "bundle.flags";      // relative
  std::map<std::string, uint64_t> seeds;      // by stage
  std::vector<StageRecord> stages;
  // Percent correct (ADD/ADD-S < 0.1 d) on the bundle's own held-out
  // generated tables, by configuration ("brachmann", "cnn",
  // "cnn_initial"); validation_instances of them.
  std::map<std::string, double> validation_percent;
  int validation_instances = 0;
};

void WriteBundleManifest(const std::string& path,
                         const BundleManifest& manifest);
// Throws posesynth::Error naming the file and the key at fault.
BundleManifest ReadBundleManifest(const std::string& path);

// A trained model: one folder holding the forest, the networks, the object
// models (models/ and models_eval/ in the BOP layout), one flagfile with
// every setting of posesynth_estimate, and bundle.json. The programs and the
// library load it as one thing.
class ModelBundle {
 public:
  // Throws posesynth::Error naming the file: a folder without bundle.json,
  // a manifest of a newer format version, a file the manifest names that is
  // missing (forest, networks, flagfile, each object's mesh).
  static ModelBundle Load(const std::string& dir);
  // Whether dir holds a bundle's manifest (it need not be complete).
  static bool IsBundle(const std::string& dir);

  const std::string& root() const { return root_; }
  const BundleManifest& manifest() const { return manifest_; }
  std::string ForestPath() const;
  std::vector<std::string> CnnWeightPaths() const;
  // The BOP dataset root of the models (the bundle folder itself).
  const std::string& ModelsRoot() const { return root_; }
  std::vector<int> ObjectIds() const;

  // Throws posesynth::Error naming the bundle for an id it lacks.
  void RequireObjects(const std::vector<int>& obj_ids) const;

  // The flagfile's "--name=value" settings in file order, its file names
  // (--forest, --cnn_weights) made absolute.
  const std::vector<std::pair<std::string, std::string>>& settings() const {
    return settings_;
  }
  // The value of a setting, or fallback when the flagfile has none.
  std::string Setting(const std::string& name,
                      const std::string& fallback) const;

  // The estimator and energies the flagfile sets, on the library's defaults
  // for what it leaves out (as posesynth_estimate --bundle runs them).
  PoseEstimatorConfig EstimatorConfig() const;
  EnergyFactoryConfig EnergyConfig() const;
  std::string EnergyName() const { return Setting("energy", "brachmann"); }

 private:
  std::string root_;
  BundleManifest manifest_;
  std::vector<std::pair<std::string, std::string>> settings_;
};

}  // namespace posesynth

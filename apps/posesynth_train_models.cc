// posesynth_train_models: from a user's meshes to a trained model bundle in
// one command. It imports the meshes into the BOP layout, generates the
// training tables with the settings that transfer to real frames
// (configs/transfer.flags), trains the forest of Brachmann et al. 2014,
// generates tables for the CNN energy of Krull et al. 2015 and trains it by
// maximum likelihood, chooses the weight of Brachmann's energy beside it,
// and validates Brachmann's energy, the CNN and the CNN at its initial
// weights on held-out tables it generates itself (paper-like, occluded).
//
//   posesynth_train_models --models=my_meshes/ --output=my_bundle
//       [--objects=1,2] [--budget=fast|default|paper] [--threads=2]
//   posesynth_estimate --bundle=my_bundle --dataset=D --split=test
//
// Each stage is a posesynth program run as a child process, its outputs
// kept under BUNDLE/.work and its record (command, wall time, peak memory)
// written atomically to BUNDLE/.stages once it succeeds: a killed run
// started again with the same flags repeats only the stage it was in (the
// CNN's training resumes from its last checkpoint), and a finished stage is
// reused. The budget's sizes are configs/budget_<budget>.flags; a flag given
// on the command line overrides its budget.

#include <gflags/gflags.h>
#include <glog/logging.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app_flags.h"
#include "posesynth/bundle/model_bundle.h"
#include "posesynth/bundle/model_import.h"
#include "posesynth/bundle/stage_runner.h"
#include "posesynth/bundle/validation_summary.h"
#include "posesynth/cnn/weights_file.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/io/mesh_import.h"
#include "posesynth_commit.h"

DEFINE_string(models, "",
              "a BOP models/ folder, or a folder of mesh files (required)");
DEFINE_string(output, "", "the bundle folder to make (required)");
DEFINE_string(objects, "", "object ids to train for (empty: all)");
DEFINE_string(mesh_unit, "mm", "unit of plain mesh files: mm or m");
DEFINE_int32(max_render_triangles, 50000,
             "meshes above this are decimated for rendering (models/) and "
             "kept whole for evaluation (models_eval/)");
DEFINE_string(budget, "default",
              "fast (about 10 min for 1-3 objects on 2 cores), default "
              "(about 45 min) or paper: configs/budget_<budget>.flags");
DEFINE_int32(threads, 0, "threads of every stage (0: all cores)");
DEFINE_uint64(seed, 1, "seed of every stage (each its own fork of it)");
DEFINE_string(config_dir, POSESYNTH_SOURCE_DIR "/configs",
              "where transfer.flags, paper.flags and the budgets are");
DEFINE_string(distractor_roots, POSESYNTH_SOURCE_DIR "/data/lmo",
              "BOP roots whose models clutter the tables (comma-separated)");
// The budget: sizes of each stage (configs/budget_*.flags).
DEFINE_int32(bundle_forest_tables, 600, "tables the forest trains on");
DEFINE_int32(bundle_forest_trees, 3, "trees of the forest");
DEFINE_int32(bundle_forest_features, 200, "features tried per node");
DEFINE_int32(bundle_forest_object_px, 250, "object pixels per table");
DEFINE_int32(bundle_forest_background_px, 750, "background pixels per table");
DEFINE_int32(bundle_cnn_train_tables, 120, "tables the CNN trains on");
DEFINE_int32(bundle_cnn_val_tables, 30,
             "tables of the CNN's validation and of the weight's choice");
DEFINE_int32(bundle_cnn_steps, 600, "SGD steps of the CNN (0: no CNN)");
DEFINE_int32(bundle_cnn_validation_interval, 100, "steps between validations");
DEFINE_int32(bundle_cnn_val_images, 25, "validation images of the CNN");
DEFINE_string(bundle_residual_weights, "0,10,30",
              "weights of Brachmann's energy beside the CNN to choose from "
              "(one: taken without tuning)");
DEFINE_int32(bundle_residual_frames, 20, "tables the weight is chosen on");
DEFINE_int32(bundle_validation_tables, 40, "held-out tables of validation");
DEFINE_int32(bundle_num_hypotheses, 210, "RANSAC hypotheses per object");
DEFINE_int32(bundle_inlier_num_refined, 25, "hypotheses refined");
DEFINE_int32(bundle_preemptive_keep, 50,
             "hypotheses of most consensus the energy scores when the bundle "
             "estimates (0: all; docs/performance.md)");
DEFINE_int32(bundle_energy_max_triangles, 5000,
             "triangles of the energies' meshes when the bundle estimates");

namespace posesynth {
namespace {

namespace fs = std::filesystem;

std::string Dir(const std::string& path) {
  return fs::absolute(path).lexically_normal().string();
}

std::string Program(const std::string& name) {
  return (fs::read_symlink("/proc/self/exe").parent_path() / name).string();
}

// The budget's flags as defaults: a flag the command line set keeps its
// value.
void ApplyBudget() {
  const std::string path =
      FLAGS_config_dir + "/budget_" + FLAGS_budget + ".flags";
  if (!fs::is_regular_file(path)) {
    throw Error("--budget=" + FLAGS_budget + ": no budget file " + path +
                " (budgets: fast, default, paper)");
  }
  const FlagfileContents contents =
      ReadFlagfile(path, [](const std::string& name) {
        gflags::CommandLineFlagInfo info;
        return gflags::GetCommandLineFlagInfo(name.c_str(), &info);
      });
  for (const FlagSetting& flag : contents.flags) {
    gflags::SetCommandLineOptionWithMode(flag.name.c_str(), flag.value.c_str(),
                                         gflags::SET_FLAG_IF_DEFAULT);
  }
}

// What the run was asked, kept in .stages/request.txt: a rerun with other
// flags would mix two bundles' stages.
std::string Request(const std::vector<int>& obj_ids) {
  std::ostringstream text;
  text << "models=" << Dir(FLAGS_models) << "\nobjects=";
  for (int id : obj_ids) text << id << ",";
  text << "\nmesh_unit=" << FLAGS_mesh_unit
       << "\nmax_render_triangles=" << FLAGS_max_render_triangles
       << "\nbudget=" << FLAGS_budget << "\nseed=" << FLAGS_seed << "\n";
  // The budget's sizes (every --bundle_* flag, in gflags' order) and the
  // clutter.
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const gflags::CommandLineFlagInfo& flag : flags) {
    if (flag.name.rfind("bundle_", 0) == 0 || flag.name == "distractor_roots") {
      text << flag.name << "=" << flag.current_value << "\n";
    }
  }
  return text.str();
}

// Refuses an output folder that holds a finished bundle or files of
// something else; a folder of an unfinished run of the same request is
// resumed.
void PrepareOutput(const std::string& root, const std::string& request) {
  const fs::path stages = fs::path(root) / ".stages";
  if (ModelBundle::IsBundle(root)) {
    throw Error(root + " holds a bundle already (" + root +
                "/bundle.json): choose another --output or delete it");
  }
  if (fs::exists(root) && !fs::is_directory(root)) {
    throw Error(root + " is a file, not a bundle folder");
  }
  if (fs::is_directory(root) && !fs::is_empty(root) &&
      !fs::is_directory(stages)) {
    throw Error(root +
                " holds other files: --output must be a new or empty "
                "folder, or the folder of an unfinished run to resume");
  }
  fs::create_directories(stages);
  const std::string request_path = (stages / "request.txt").string();
  if (fs::is_regular_file(request_path)) {
    std::ifstream in(request_path);
    std::stringstream old;
    old << in.rdbuf();
    if (old.str() != request) {
      throw Error(root + " holds an unfinished run of other settings (" +
                  request_path + "):\n" + old.str() +
                  "run it with those, or choose another --output");
    }
    LOG(INFO) << "resuming the unfinished run in " << root;
  } else {
    WriteFileAtomically(request_path, request);
  }
}

std::string IdList(const std::vector<int>& ids) {
  std::string list;
  for (int id : ids) list += (list.empty() ? "" : ",") + std::to_string(id);
  return list;
}

// The settings of posesynth_estimate in the bundle: the paper's search and
// Brachmann's energy (configs/paper.flags), the budget's hypothesis counts,
// preemptive scoring with Brachmann's energy (a frame in under a second at
// the same accuracy; it costs the CNN 1-2 points, docs/performance.md), the
// mesh size, the bundle's files (relative to the bundle) and the energy
// chosen.
std::string BundleFlagfile(const std::string& energy, bool has_cnn) {
  const FlagfileContents paper =
      ReadFlagfile(FLAGS_config_dir + "/paper.flags",
                   [](const std::string&) { return true; });
  std::ostringstream text;
  text << "# posesynth model bundle: the settings of posesynth_estimate\n"
          "# (made by posesynth_train_models; names of the bundle's files are\n"
          "# relative to this folder). Flags given on the command line\n"
          "# override these.\n";
  static const std::vector<std::string> kPrefixes = {
      "num_hypotheses", "hypothesis_", "refinement",
      "inlier_",        "brachmann_",  "energy_max_",
      "ceres_",         "anneal_",     "forest_consensus_"};
  for (const FlagSetting& flag : paper.flags) {
    const std::string& name = flag.name;
    bool keep = false;
    for (const std::string& prefix : kPrefixes) {
      keep = keep || name.rfind(prefix, 0) == 0;
    }
    if (keep && name != "num_hypotheses" && name != "inlier_num_refined" &&
        name != "energy_max_triangles") {
      text << flag.line << "\n";
    }
  }
  text << "--num_hypotheses=" << FLAGS_bundle_num_hypotheses << "\n"
       << "--inlier_num_refined=" << FLAGS_bundle_inlier_num_refined << "\n"
       << "--preemptive_keep="
       << (energy == "brachmann" ? FLAGS_bundle_preemptive_keep : 0) << "\n"
       << "--energy_max_triangles=" << FLAGS_bundle_energy_max_triangles << "\n"
       << "--forest=forest.bin\n"
       << "--energy=" << energy << "\n";
  if (has_cnn) text << "--cnn_weights=cnn.pscnn\n";
  return text.str();
}

class Chain {
 public:
  Chain(std::string root, int num_stages)
      : root_(std::move(root)),
        records_((fs::path(root_) / ".stages").string()),
        num_stages_(num_stages),
        start_(std::chrono::steady_clock::now()) {}

  // Runs the stage (or reuses it), saying which it is and how far the chain
  // is; output_dir, when given, is emptied before a stage not yet done (a
  // killed generation leaves part of a dataset).
  StageRecord Run(const std::string& name, std::vector<std::string> argv,
                  const std::string& output_dir = "") {
    // The flagfiles name each other relative to the folder above configs/.
    const std::string working_dir =
        fs::path(FLAGS_config_dir).parent_path().string();
    ++done_;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    const bool reused = StageDone(name, records_);
    std::fprintf(stderr, "\n== stage %d/%d %s%s (%.0f s into this run)\n",
                 done_, num_stages_, name.c_str(),
                 reused ? ": done before, reused" : "", elapsed);
    if (!reused && !output_dir.empty()) fs::remove_all(output_dir);
    StageRecord record =
        RunStage({name, std::move(argv), working_dir}, records_);
    records_list_.push_back(record);
    return record;
  }

  // A stage run in this process; work() runs again when it was done before
  // (it must re-read what it made), its first record kept.
  template <typename Work>
  void RunHere(const std::string& name, Work work) {
    ++done_;
    const bool reused = StageDone(name, records_);
    std::fprintf(stderr, "\n== stage %d/%d %s%s\n", done_, num_stages_,
                 name.c_str(), reused ? ": done before, reused" : "");
    if (reused) {
      work();
      records_list_.push_back(ReadStageRecord(name, records_));
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    work();
    StageRecord record;
    record.name = name;
    record.command = "(in posesynth_train_models)";
    record.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    record.peak_rss_mb = usage.ru_maxrss / 1024.0;  // KiB
    WriteStageRecord(record, records_);
    records_list_.push_back(record);
  }

  const std::vector<StageRecord>& records() const { return records_list_; }

 private:
  std::string root_;
  std::string records_;
  int num_stages_;
  int done_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::vector<StageRecord> records_list_;
};

std::string ReportMarkdown(const BundleManifest& manifest,
                           const std::vector<ImportedObject>& objects) {
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(2);
  text << "# Model bundle report\n\n"
       << "Made by posesynth_train_models at commit " << manifest.commit
       << " with --budget=" << manifest.budget << ".\n\n"
       << "| id | name | diameter mm | triangles (rendered) | colour | "
          "symmetric |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const ImportedObject& object : objects) {
    text << "| " << object.object.obj_id << " | " << object.object.name << " | "
         << object.object.diameter_mm << " | " << object.triangles << " ("
         << object.render_triangles << ") | " << object.color_source << " | "
         << (object.symmetric ? "yes" : "no") << " |\n";
  }
  text << "\n## Validation\n\nPercent correct (ADD, ADD-S for symmetric "
          "objects, below 10% of the diameter) on "
       << manifest.validation_instances
       << " instances of held-out generated 640x480 tables:\n\n"
          "| energy | percent correct |\n| --- | --- |\n";
  for (const auto& [name, percent] : manifest.validation_percent) {
    text << "| " << name << " | " << percent << " |\n";
  }
  text << "\nposesynth_estimate --bundle uses the energy its flagfile names "
          "(bundle.flags).\n\n![accuracy versus occlusion]"
          "(accuracy_vs_occlusion.png)\n\n## Stages\n\n"
          "| stage | wall s | peak MB |\n| --- | --- | --- |\n";
  text.precision(0);
  for (const StageRecord& stage : manifest.stages) {
    text << "| " << stage.name << " | " << stage.wall_s << " | "
         << stage.peak_rss_mb << " |\n";
  }
  return text.str();
}

int Main() {
  if (FLAGS_models.empty() || FLAGS_output.empty()) {
    throw Error("--models and --output are required");
  }
  ApplyBudget();
  const MeshUnit unit = ParseMeshUnit("mesh_unit", FLAGS_mesh_unit);
  const int threads =
      FLAGS_threads > 0 ? FLAGS_threads
                        : static_cast<int>(std::thread::hardware_concurrency());
  const std::string root = Dir(FLAGS_output);
  // The stages run in the folder above configs/: every path absolute.
  FLAGS_config_dir = Dir(FLAGS_config_dir);
  std::string distractors;
  for (const std::string& item : SplitList(FLAGS_distractor_roots)) {
    distractors += (distractors.empty() ? "" : ",") + Dir(item);
  }
  FLAGS_distractor_roots = distractors;
  const std::string work = root + "/.work";
  const std::vector<int> asked = ParseIdList("objects", FLAGS_objects);
  if (!fs::is_directory(FLAGS_models)) {
    throw Error(FLAGS_models + ": no such models folder");
  }
  PrepareOutput(root, Request(asked));
  // llvmpipe on the calling thread, libgomp's threads asleep between
  // torch's regions: as scripts/test.sh runs the programs.
  setenv("LP_NUM_THREADS", "0", 0);
  setenv("OMP_WAIT_POLICY", "passive", 0);
  LOG(INFO) << "posesynth_train_models: seed " << FLAGS_seed << ", budget "
            << FLAGS_budget << ", " << threads << " threads\nconfiguration:\n"
            << gflags::CommandlineFlagsIntoString();

  const bool with_cnn = FLAGS_bundle_cnn_steps > 0;
  const std::vector<std::string> residual_weights =
      SplitList(FLAGS_bundle_residual_weights);
  if (with_cnn && residual_weights.empty()) {
    throw Error("--bundle_residual_weights is empty");
  }
  Chain chain(root, with_cnn ? 15 : 6);

  std::vector<ImportedObject> objects;
  chain.RunHere("import_models", [&] {
    ModelImportOptions options;
    options.models_dir = FLAGS_models;
    options.unit = unit;
    options.obj_ids = asked;
    options.max_render_triangles = FLAGS_max_render_triangles;
    objects = ImportModels(options, root);
  });
  std::vector<int> obj_ids;
  for (const ImportedObject& object : objects) {
    obj_ids.push_back(object.object.obj_id);
    std::fprintf(stderr,
                 "object %d: %s (%s), diameter %.1f mm, %d triangles, "
                 "colour: %s%s\n",
                 object.object.obj_id, object.object.name.c_str(),
                 object.source.c_str(), object.object.diameter_mm,
                 object.triangles, object.color_source.c_str(),
                 object.symmetric ? ", symmetric" : "");
    if (!object.warning.empty()) LOG(WARNING) << object.warning;
  }
  const std::string ids = IdList(obj_ids);
  const std::string seed = std::to_string(FLAGS_seed);
  const std::string transfer =
      "--flagfile=" + FLAGS_config_dir + "/transfer.flags";
  const std::string paper = "--flagfile=" + FLAGS_config_dir + "/paper.flags";
  const std::string threads_text = std::to_string(threads);
  // Tables of the bundle's objects among the distractors, images_per_scene
  // views of each arrangement.
  const auto generate =
      [&](const std::string& flagfile, const std::string& split, int tables,
          int seed_offset, const std::string& dir, int images_per_scene) {
        const int scenes =
            std::max(1, (tables + images_per_scene - 1) / images_per_scene);
        return std::vector<std::string>{
            Program("posesynth_generate"),
            flagfile,
            "--synth_split=test",
            "--synth_split_name=" + split,
            "--synth_num_scenes=" + std::to_string(scenes),
            "--synth_images_per_scene=" + std::to_string(images_per_scene),
            "--synth_seed=" + std::to_string(FLAGS_seed * 100 + seed_offset),
            "--synth_models_root=" + root,
            "--synth_obj_ids=" + ids,
            "--synth_distractor_roots=" + FLAGS_distractor_roots,
            "--synth_num_threads=" + threads_text,
            "--synth_output_dir=" + dir};
      };

  const std::string forest_data = work + "/forest_data";
  chain.Run("generate_forest_tables",
            generate(transfer, "train", FLAGS_bundle_forest_tables, 1,
                     forest_data, 4),
            forest_data);
  chain.Run("train_forest",
            {Program("posesynth_train_forest"), transfer,
             "--forest_dataset=" + forest_data, "--forest_obj_ids=" + ids,
             "--forest_eval_split=",
             "--forest_num_trees=" + std::to_string(FLAGS_bundle_forest_trees),
             "--forest_features_per_node=" +
                 std::to_string(FLAGS_bundle_forest_features),
             "--forest_object_pixels_per_image=" +
                 std::to_string(FLAGS_bundle_forest_object_px),
             "--forest_background_pixels_per_image=" +
                 std::to_string(FLAGS_bundle_forest_background_px),
             "--forest_num_threads=" + threads_text, "--forest_seed=" + seed,
             "--forest_output=" + root + "/forest.bin"});

  const std::string cnn_data = work + "/cnn_data";
  const std::string cnn_dir = work + "/cnn";
  const std::string search =
      "--num_hypotheses=" + std::to_string(FLAGS_bundle_num_hypotheses);
  const std::string refined =
      "--inlier_num_refined=" + std::to_string(FLAGS_bundle_inlier_num_refined);
  if (with_cnn) {
    chain.Run("generate_cnn_tables",
              generate(paper, "cnn_train", FLAGS_bundle_cnn_train_tables, 2,
                       cnn_data + "/train", 4),
              cnn_data + "/train");
    chain.Run("generate_cnn_validation_tables",
              generate(paper, "cnn_val", FLAGS_bundle_cnn_val_tables, 3,
                       cnn_data + "/val", 1),
              cnn_data + "/val");
    // The network and search of models/cnn_lmo_640.pscnn (models/README.md):
    // the demo's size at 640x480, the mean pool, the demo's search in
    // training.
    chain.Run(
        "train_cnn",
        {Program("posesynth_train_cnn"),
         paper,
         "--cnn_train_dataset=" + cnn_data + "/train",
         "--cnn_train_split=cnn_train",
         "--cnn_train_obj_ids=" + ids,
         "--cnn_val_dataset=" + cnn_data + "/val",
         "--cnn_val_split=cnn_val",
         "--cnn_val_obj_ids=" + ids,
         "--cnn_val_max_images=" + std::to_string(FLAGS_bundle_cnn_val_images),
         "--cnn_forest=" + root + "/forest.bin",
         "--cnn_threads=" + threads_text,
         "--cnn_validation_interval=" +
             std::to_string(FLAGS_bundle_cnn_validation_interval),
         "--cnn_steps=" + std::to_string(FLAGS_bundle_cnn_steps),
         "--cnn_input_px=40",
         "--cnn_conv1=16",
         "--cnn_conv2=16",
         "--cnn_conv3=16",
         "--cnn_conv4=32",
         "--cnn_fc1=32",
         "--cnn_fc2=32",
         "--cnn_global_pool=mean",
         "--cnn_seed=" + seed,
         "--num_hypotheses=60",
         "--inlier_num_refined=5",
         "--inlier_max_steps=20",
         "--cnn_output_dir=" + cnn_dir});
    // Brachmann's weight beside f, chosen on the CNN's validation tables.
    const auto tune = [&](const std::string& weights, const std::string& out,
                          const std::string& grid, int frames) {
      return std::vector<std::string>{Program("posesynth_tune_residual"),
                                      paper,
                                      "--dataset=" + cnn_data + "/val",
                                      "--split=cnn_val",
                                      "--objects=" + ids,
                                      "--forest=" + root + "/forest.bin",
                                      "--seed=" + seed,
                                      "--threads=" + threads_text,
                                      "--energy=cnn",
                                      "--cnn_weights=" + weights,
                                      "--output_weights=" + out,
                                      "--residual_brachmann_weights=" + grid,
                                      "--max_frames=" + std::to_string(frames),
                                      search,
                                      refined};
    };
    chain.Run(
        "choose_brachmann_weight",
        tune(cnn_dir + "/cnn_weights.pscnn", root + "/cnn.pscnn",
             FLAGS_bundle_residual_weights,
             residual_weights.size() == 1 ? 1 : FLAGS_bundle_residual_frames));
    std::ostringstream alpha;
    alpha << ReadWeightsFile(root + "/cnn.pscnn").header.brachmann_weight;
    chain.Run("initial_weights",
              tune(cnn_dir + "/cnn_initial_weights.pscnn",
                   work + "/cnn_initial.pscnn", alpha.str(), 1));
  }

  // Held-out validation: paper-like tables of another seed, estimated with
  // the bundle's own flagfile. One view per arrangement: the occlusion of a
  // few arrangements' views varies with the arrangement (4 views of 5
  // tables were 0.82 visible on average, 4 of 10 tables of another seed
  // 0.68), so views of one table are not independent.
  WriteFileAtomically(root + "/bundle.flags",
                      BundleFlagfile("brachmann", with_cnn));
  const std::string val_data = work + "/validation_data";
  chain.Run(
      "generate_validation_tables",
      generate(paper, "val", FLAGS_bundle_validation_tables, 4, val_data, 1),
      val_data);
  BundleManifest manifest;
  std::vector<std::pair<std::string, std::string>> configurations = {
      {"brachmann", ""}};
  if (with_cnn) {
    configurations.push_back({"cnn", root + "/cnn.pscnn"});
    configurations.push_back({"cnn_initial", work + "/cnn_initial.pscnn"});
  }
  for (const auto& [name, weights] : configurations) {
    const std::string results = work + "/validation_" + name + ".csv";
    const std::string eval = work + "/validation_" + name;
    std::vector<std::string> estimate = {Program("posesynth_estimate"),
                                         "--flagfile=" + root + "/bundle.flags",
                                         "--forest=" + root + "/forest.bin",
                                         "--dataset=" + val_data,
                                         "--split=val",
                                         "--objects=" + ids,
                                         "--seed=" + seed,
                                         "--threads=" + threads_text,
                                         "--report_accuracy=false",
                                         "--output=" + results};
    if (weights.empty()) {
      estimate.push_back("--energy=brachmann");
    } else {
      estimate.push_back("--energy=cnn");
      estimate.push_back("--cnn_weights=" + weights);
      estimate.push_back("--preemptive_keep=0");  // as BundleFlagfile("cnn")
    }
    chain.Run("validate_" + name, estimate);
    chain.Run(
        "evaluate_" + name,
        {Program("posesynth_eval"), "--dataset=" + val_data, "--split=val",
         "--objects=" + ids, "--results=" + results, "--out=" + eval});
    const ValidationCount count = ReadValidationCount(eval + "/summary.json");
    manifest.validation_percent[name] = count.percent_correct;
    manifest.validation_instances = count.num_instances;
  }

  // The energy of the bundle: the CNN where it beat Brachmann's on the
  // bundle's own validation, else Brachmann's.
  const bool cnn_wins =
      with_cnn && manifest.validation_percent.at("cnn") >
                      manifest.validation_percent.at("brachmann");
  const std::string energy = cnn_wins ? "cnn" : "brachmann";
  WriteFileAtomically(root + "/bundle.flags", BundleFlagfile(energy, with_cnn));
  fs::copy_file(work + "/validation_" + energy + "/accuracy_vs_occlusion.png",
                root + "/accuracy_vs_occlusion.png",
                fs::copy_options::overwrite_existing);

  manifest.commit = POSESYNTH_COMMIT;  // the build's (posesynth_commit.h)
  manifest.budget = FLAGS_budget;
  for (const ImportedObject& object : objects) {
    manifest.objects.push_back(object.object);
  }
  manifest.forest_file = "forest.bin";
  if (with_cnn) manifest.cnn_weight_files = {"cnn.pscnn"};
  manifest.seeds = {{"all stages", FLAGS_seed}};
  manifest.stages = chain.records();
  WriteFileAtomically(root + "/report.md", ReportMarkdown(manifest, objects));
  // Last: bundle.json makes the folder a bundle.
  WriteBundleManifest(root + "/bundle.json", manifest);

  double total_s = 0.0;
  for (const StageRecord& stage : manifest.stages) total_s += stage.wall_s;
  std::printf("\nbundle %s: %zu objects, energy %s, %.0f s of stages\n",
              root.c_str(), objects.size(), energy.c_str(), total_s);
  std::printf("validation (%d held-out instances), percent correct:\n",
              manifest.validation_instances);
  for (const auto& [name, percent] : manifest.validation_percent) {
    std::printf("  %-12s %6.2f\n", name.c_str(), percent);
  }
  std::printf(
      "report: %s/report.md\nestimate with: posesynth_estimate "
      "--bundle=%s --dataset=D --split=test --output=R.csv\n",
      root.c_str(), root.c_str());
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_train_models",
      "posesynth_train_models --models=DIR --output=BUNDLE [--objects=1,2] "
      "[--budget=fast|default|paper] [--threads=N]",
      argc, argv, [] { return posesynth::Main(); });
}

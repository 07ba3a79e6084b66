// posesynth_train_forest: trains the object-coordinate forest of Brachmann
// et al. 2014 on the train split of a BOP dataset, saves it, prints and
// writes training statistics and the accuracy on a held-out split (JSON),
// and with --forest_visualize writes probability and object-coordinate PNGs
// (Krull et al. 2015, Fig. 2b) beside the ground-truth coordinates.
//
//   posesynth_train_forest --flagfile=configs/small.flags
//       --forest_dataset=/tmp/lmo_synth --forest_output=/tmp/forest.bin
//       --forest_visualize=/tmp/forest_png        (one command line)
// With --forest_input=<file> it skips training and evaluates/visualises
// that forest. Training does not resume: the forest is saved (whole, or not
// at all) once every tree is trained, and an interrupted run starts again
// from its first tree.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app_flags.h"
#include "forest_flags.h"
#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/forest/forest.h"
#include "posesynth/forest/forest_evaluation.h"
#include "posesynth/forest/forest_parameters.h"
#include "posesynth/forest/forest_training_data.h"
#include "posesynth/forest/forest_visualization.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/render_allocator.h"

// The forest's flags start from the library's config structs, the one
// source of the defaults (defined, so initialised, before the flags); the
// paper's values and posesynth's choices are set in configs/.
namespace posesynth::flag_defaults {
const ForestParameters kForest;
const TrainingDataOptions kTrainingData;
}  // namespace posesynth::flag_defaults

DEFINE_string(forest_dataset, "", "BOP dataset root (required)");
DEFINE_string(forest_obj_ids, "",
              "comma-separated object ids; empty: all of models_info.json");
DEFINE_string(forest_train_split, "train", "split to train on");
DEFINE_string(forest_eval_split, "test",
              "held-out split to evaluate on; empty: none");
DEFINE_int32(forest_num_trees, posesynth::flag_defaults::kForest.num_trees,
             "trees");
DEFINE_int32(forest_max_depth, posesynth::flag_defaults::kForest.max_depth,
             "maximum tree depth");
DEFINE_int32(forest_min_samples_per_node,
             posesynth::flag_defaults::kForest.min_samples_per_node,
             "a split keeps at least this many pixels in each child");
DEFINE_int32(forest_features_per_node,
             posesynth::flag_defaults::kForest.features_per_node,
             "random features tried per node");
DEFINE_int32(forest_thresholds_per_feature,
             posesynth::flag_defaults::kForest.thresholds_per_feature,
             "thresholds tried per feature");
DEFINE_double(forest_max_offset_pxm,
              posesynth::flag_defaults::kForest.max_offset_pxm,
              "feature offsets, pixel * metre");
DEFINE_int32(forest_cells_per_axis,
             posesynth::flag_defaults::kForest.cells_per_axis,
             "split objective grid cells per axis");
DEFINE_double(forest_mean_shift_bandwidth_mm,
              posesynth::flag_defaults::kForest.mean_shift_bandwidth_mm,
              "leaf mean-shift kernel");
DEFINE_double(forest_probe_color_sigma_px,
              posesynth::flag_defaults::kForest.probe_smoothing.color_sigma_px,
              "features probe the colour blurred by this Gaussian sigma, px "
              "(0: unfiltered, as Brachmann et al. 2014)");
DEFINE_int32(forest_probe_depth_median_px,
             posesynth::flag_defaults::kForest.probe_smoothing.depth_median_px,
             "features probe the depth median-filtered over this window, px "
             "(3 or 5; 0: unfiltered)");
DEFINE_int32(forest_object_pixels_per_image,
             posesynth::flag_defaults::kTrainingData.object_pixels_per_image,
             "training pixels per visible object instance and image");
DEFINE_int32(
    forest_background_pixels_per_image,
    posesynth::flag_defaults::kTrainingData.background_pixels_per_image,
    "background training pixels per image");
DEFINE_int32(
    forest_leaf_object_pixels_per_image,
    posesynth::flag_defaults::kTrainingData.leaf_object_pixels_per_image,
    "per image and instance, pixels the leaves count, the "
    "structure's included (at most --forest_object_pixels_per_image: "
    "the structure's only)");
DEFINE_int32(
    forest_leaf_background_pixels_per_image,
    posesynth::flag_defaults::kTrainingData.leaf_background_pixels_per_image,
    "per image, background pixels the leaves count, likewise");
DEFINE_int32(forest_max_train_images, 0, "train images used (0: all)");
DEFINE_int32(forest_max_eval_images, 0, "evaluation images (0: all)");
// The program's own default (TrainingDataOptions' 0 renders full meshes).
DEFINE_int32(forest_max_render_triangles, 20000,
             "decimate meshes for ground-truth rendering (0: full meshes)");
DEFINE_uint64(forest_seed, 1, "training seed");
DEFINE_int32(forest_num_threads, 0,
             "threads (0: all cores); no effect on the forest");
DEFINE_string(forest_output, "", "where to save the trained forest");
DEFINE_string(forest_input, "", "a saved forest: skip training");
DEFINE_string(forest_stats_json, "",
              "training statistics and accuracy as JSON; empty: "
              "<forest_output>.json");
DEFINE_string(forest_visualize, "",
              "directory for probability and coordinate PNGs; empty: none");
DEFINE_int32(forest_visualize_images, 3, "evaluation images to visualise");

namespace posesynth {
namespace {

ForestParameters ParametersFromFlags() {
  ForestParameters p;
  p.num_trees = FLAGS_forest_num_trees;
  p.max_depth = FLAGS_forest_max_depth;
  p.min_samples_per_node = FLAGS_forest_min_samples_per_node;
  p.features_per_node = FLAGS_forest_features_per_node;
  p.thresholds_per_feature = FLAGS_forest_thresholds_per_feature;
  p.max_offset_pxm = FLAGS_forest_max_offset_pxm;
  p.cells_per_axis = FLAGS_forest_cells_per_axis;
  p.mean_shift_bandwidth_mm = FLAGS_forest_mean_shift_bandwidth_mm;
  p.probe_smoothing.color_sigma_px = FLAGS_forest_probe_color_sigma_px;
  p.probe_smoothing.depth_median_px = FLAGS_forest_probe_depth_median_px;
  p.Validate();
  return p;
}

int Run() {
  if (FLAGS_forest_dataset.empty()) throw Error("--forest_dataset is required");
  if (FLAGS_forest_input.empty() && FLAGS_forest_output.empty()) {
    throw Error("--forest_output is required when training");
  }
  LOG(INFO) << "configuration:\n" << gflags::CommandlineFlagsIntoString();
  const BopDataset dataset(FLAGS_forest_dataset);
  nlohmann::json stats;
  Forest forest;
  if (!FLAGS_forest_input.empty()) {
    forest = Forest::Load(FLAGS_forest_input);
    LOG(INFO) << "loaded " << FLAGS_forest_input << " (seed " << forest.seed()
              << ", " << forest.parameters().ToString() << ")";
  } else {
    const ForestParameters parameters = ParametersFromFlags();
    TrainingDataOptions options;
    options.split = FLAGS_forest_train_split;
    options.obj_ids = ParseIdList("forest_obj_ids", FLAGS_forest_obj_ids);
    options.object_pixels_per_image = FLAGS_forest_object_pixels_per_image;
    options.background_pixels_per_image =
        FLAGS_forest_background_pixels_per_image;
    options.leaf_object_pixels_per_image =
        FLAGS_forest_leaf_object_pixels_per_image;
    options.leaf_background_pixels_per_image =
        FLAGS_forest_leaf_background_pixels_per_image;
    options.max_images = FLAGS_forest_max_train_images;
    options.max_render_triangles = FLAGS_forest_max_render_triangles;
    options.probe_smoothing = parameters.probe_smoothing;
    options.num_threads = FLAGS_forest_num_threads;
    LOG(INFO) << "seed " << FLAGS_forest_seed << ", " << parameters.ToString();
    LOG(INFO) << "training does not resume: " << FLAGS_forest_output
              << " is written once all " << parameters.num_trees
              << " trees are trained, and an interrupted run restarts from "
                 "the first tree";
    const Rng rng(FLAGS_forest_seed);
    const TrainingSet training_set =
        BuildTrainingSet(dataset, options, rng.Fork(0));
    forest = Forest::Train(training_set, parameters, FLAGS_forest_seed,
                           FLAGS_forest_num_threads, true);
    forest.Save(FLAGS_forest_output);
    const ForestTrainingStatistics& s = forest.training_statistics();
    std::printf(
        "\ntrained on %lld pixels (leaves: %lld more) of %d images in %.1f "
        "s\n",
        static_cast<long long>(s.num_pixels),
        static_cast<long long>(s.num_leaf_pixels), s.num_images, s.seconds);
    std::printf("%-6s %8s %8s %10s %10s\n", "tree", "nodes", "leaves",
                "max depth", "mean depth");
    nlohmann::json trees = nlohmann::json::array();
    for (size_t t = 0; t < s.trees.size(); ++t) {
      const TreeStatistics& tree = s.trees[t];
      std::printf("%-6zu %8d %8d %10d %10.2f\n", t, tree.num_nodes,
                  tree.num_leaves, tree.max_leaf_depth, tree.mean_leaf_depth);
      trees.push_back({{"nodes", tree.num_nodes},
                       {"leaves", tree.num_leaves},
                       {"max_leaf_depth", tree.max_leaf_depth},
                       {"mean_leaf_depth", tree.mean_leaf_depth}});
    }
    stats["training"] = {
        {"pixels", s.num_pixels}, {"leaf_pixels", s.num_leaf_pixels},
        {"images", s.num_images}, {"class_counts", s.class_counts},
        {"seconds", s.seconds},   {"trees", trees}};
    LOG(INFO) << "saved " << FLAGS_forest_output;
  }
  stats["seed"] = forest.seed();
  stats["parameters"] = forest.parameters().ToString();
  forest.set_neighbourhood_consensus(NeighbourhoodConsensusFromFlags());
  stats["neighbourhood_consensus"] =
      forest.neighbourhood_consensus().ToString();
  LOG(INFO) << "predicting with "
            << forest.neighbourhood_consensus().ToString();

  if (!FLAGS_forest_eval_split.empty()) {
    const std::vector<ObjectForestAccuracy> accuracies = EvaluateForest(
        forest, dataset, FLAGS_forest_eval_split, FLAGS_forest_max_eval_images,
        FLAGS_forest_max_render_triangles, FLAGS_forest_num_threads, true);
    // Coordinates of the best tree on all visible pixels (strict: a pixel
    // without a mode counts as wrong), against the box centre, and on the
    // visible pixels segmented as the object; the speckle: the share of
    // neighbouring visible pixels whose coordinates jump by over 1 cm.
    std::printf(
        "\naccuracy on %s (coordinates in mm)\n"
        "%-6s %6s %9s %6s %7s | %7s %7s %6s | %9s %7s %6s | %5s %5s\n",
        FLAGS_forest_eval_split.c_str(), "obj_id", "images", "visible", "IoU",
        "trivial", "median", "centre", "<=2cm", "segmented", "median", "<=2cm",
        "jumps", "truth");
    nlohmann::json rows = nlohmann::json::array();
    for (const ObjectForestAccuracy& a : accuracies) {
      std::printf(
          "%-6d %6d %9lld %6.3f %7.3f | %7.1f %7.1f %6.3f | %9lld %7.1f "
          "%6.3f | %5.3f %5.3f\n",
          a.obj_id, a.num_images, static_cast<long long>(a.visible_pixels),
          a.iou, a.trivial_iou, a.median_error_mm, a.trivial_median_error_mm,
          a.within_20mm, static_cast<long long>(a.segmented_pixels),
          a.segmented_median_error_mm, a.segmented_within_20mm, a.jump_share,
          a.truth_jump_share);
      rows.push_back(
          {{"obj_id", a.obj_id},
           {"images", a.num_images},
           {"visible_pixels", a.visible_pixels},
           {"iou", a.iou},
           {"trivial_iou", a.trivial_iou},
           {"median_error_mm", a.median_error_mm},
           {"within_20mm", a.within_20mm},
           {"centre_median_error_mm", a.trivial_median_error_mm},
           {"centre_within_20mm", a.trivial_within_20mm},
           {"segmented_pixels", a.segmented_pixels},
           {"segmented_median_error_mm", a.segmented_median_error_mm},
           {"segmented_within_20mm", a.segmented_within_20mm},
           {"neighbour_pairs", a.neighbour_pairs},
           {"jump_share", a.jump_share},
           {"truth_jump_share", a.truth_jump_share}});
    }
    stats["evaluation"] = {{"split", FLAGS_forest_eval_split},
                           {"objects", rows}};
  }
  if (!FLAGS_forest_visualize.empty() && !FLAGS_forest_eval_split.empty()) {
    ForestVisualizationOptions visualization;
    visualization.split = FLAGS_forest_eval_split;
    visualization.max_images = FLAGS_forest_visualize_images;
    visualization.num_threads = FLAGS_forest_num_threads;
    visualization.max_render_triangles = FLAGS_forest_max_render_triangles;
    visualization.output_dir = FLAGS_forest_visualize;
    for (const std::string& stem :
         WriteForestVisualization(forest, dataset, visualization)) {
      LOG(INFO) << "wrote " << stem << "_*.png";
    }
  }
  const std::string json_path =
      !FLAGS_forest_stats_json.empty()
          ? FLAGS_forest_stats_json
          : (!FLAGS_forest_output.empty() ? FLAGS_forest_output + ".json"
                                          : std::string());
  if (!json_path.empty()) {
    WriteFileAtomically(json_path, stats.dump(2) + "\n");
    LOG(INFO) << "wrote " << json_path;
  }
  return 0;
}

}  // namespace
}  // namespace posesynth

int main(int argc, char** argv) {
  return posesynth::RunApp(
      "posesynth_train_forest",
      "trains the object-coordinate forest of Brachmann et al. 2014 on a BOP "
      "train split and evaluates it on a held-out split. Training does not "
      "resume: the forest is written once all its trees are trained, and an "
      "interrupted run restarts from the first tree.",
      argc, argv, [] {
        // Renders the ground-truth object coordinates of every image.
        posesynth::ConfigureAllocatorForRendering();
        return posesynth::Run();
      });
}

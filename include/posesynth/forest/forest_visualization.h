#pragma once

#include <string>
#include <vector>

#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {

// Which frames the visualisation shows, and where it writes them.
struct ForestVisualizationOptions {
  std::string split = "test";
  int max_images = 3;            // the split's first images (0: all)
  int num_threads = 0;           // of the prediction (0: OpenMP's default)
  int max_render_triangles = 0;  // of the ground-truth renders (0: full)
  std::string output_dir;        // created when missing
};

// The forest's prediction on the split's first images as in Krull et al.
// 2015, Fig. 2b, written as PNGs named <output_dir>/<scene>_<image>_...:
// _rgb.png, and per object of the forest _obj<id>_probability.png, the true
// coordinates where an instance is visible (its mask_visib and in front of
// the other annotated objects) _obj<id>_truth_coordinates.png, and where the
// object is likely (p > 0.5) each tree's _obj<id>_tree<t>_coordinates.png
// and the trees' combined _obj<id>_combined_coordinates.png
// (ProbabilityImage, CoordinateImage). Returns the written files' common
// stems, <output_dir>/<scene>_<image>, in split order. Throws
// posesynth::Error (naming the file) on an image that cannot be written.
std::vector<std::string> WriteForestVisualization(
    const Forest& forest, const BopDataset& dataset,
    const ForestVisualizationOptions& options);

}  // namespace posesynth

#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "posesynth/forest/forest.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/renderer.h"

namespace posesynth {

// How well a forest's prediction matches the ground truth of one object
// over the images of a split.
struct ObjectForestAccuracy {
  int obj_id = 0;
  int num_images = 0;
  int64_t visible_pixels = 0;  // in mask_visib, with depth
  // Segmentation: prediction p > 0.5 against mask_visib (all instances),
  // over pixels with depth, summed over the images.
  double iou = 0.0;
  // The IoU of the trivial predictor "every pixel with depth is the object".
  double trivial_iou = 0.0;
  // The combined coordinates (ObjectPrediction::CombinedCoordinateMm: the
  // tree of the highest p_t holding a mode) on visible pixels against the
  // rendered ground truth; a pixel where no tree holds a mode counts as an
  // infinite error.
  double median_error_mm = 0.0;
  double within_20mm = 0.0;  // share of visible pixels within 2 cm
  // The trivial predictor "the centre of the box": its median error and
  // its share of visible pixels within 2 cm.
  double trivial_median_error_mm = 0.0;
  double trivial_within_20mm = 0.0;
  // The same two measures over the visible pixels the forest segments as
  // the object (p > 0.5), where the hypotheses draw most of their pixels.
  int64_t segmented_pixels = 0;
  double segmented_median_error_mm = 0.0;
  double segmented_within_20mm = 0.0;
  // Speckle (CountNeighbourJumps, 10 mm): over the pairs of 4-adjacent
  // visible pixels of one instance, the share whose combined coordinates
  // jump, and the same share of the rendered ground truth (the object's
  // own depth edges), which smooth coordinates approach.
  int64_t neighbour_pairs = 0;
  double jump_share = 0.0;
  double truth_jump_share = 0.0;
};

// Pairs of 4-adjacent pixels p, q with the same non-zero region label, and
// those among them whose coordinates differ by more than jump_mm (a pair
// with a NaN coordinate counts as a jump). A coordinate image that is a
// smooth function of the surface jumps only at the surface's own edges.
struct NeighbourJumps {
  int64_t pairs = 0;
  int64_t jumps = 0;
  double Share() const {
    return pairs > 0 ? static_cast<double>(jumps) / pairs : 0.0;
  }
};
// coordinates_mm: CV_32FC3 (NaN = none); region: CV_16UC1 of the same size.
// Throws posesynth::Error when the types or sizes differ.
NeighbourJumps CountNeighbourJumps(const cv::Mat& coordinates_mm,
                                   const cv::Mat& region, float jump_mm);

// Predicts every image of the split (at most max_images, spread evenly,
// 0: all) and compares with scene_gt / mask_visib, the ground-truth
// coordinates rendered with meshes decimated to max_render_triangles (0: full
// meshes). One entry per object of the forest (objects that never appear have
// num_images 0). Throws posesynth::Error naming the file at fault.
std::vector<ObjectForestAccuracy> EvaluateForest(
    const Forest& forest, const BopDataset& dataset, const std::string& split,
    int max_images, int max_render_triangles, int num_threads,
    bool show_progress);

// The frame's annotated instances rendered at their ground-truth poses
// (label 1 + index into frame.gt; object_coordinates_mm are the true object
// coordinates of the front-most instance), meshes decimated to
// max_render_triangles (0: full meshes). Creates *renderer at the frame's
// size on first use and adds each object's mesh once (*mesh_ids: obj_id ->
// mesh id), so a caller reuses both across the frames of a split.
RenderOutput RenderGroundTruth(const BopDataset& dataset, const Frame& frame,
                               int max_render_triangles,
                               std::unique_ptr<Renderer>* renderer,
                               std::map<int, int>* mesh_ids);

// Visualisations as in Krull et al. 2015, Fig. 2b: the probability as a grey
// image (CV_8UC1, 255 = 1), and object coordinates mapped to the RGB cube
// (CV_8UC3 BGR; x, y, z of the object's box to R, G, B in [0, 255]; black
// where there is no coordinate).
cv::Mat ProbabilityImage(const cv::Mat& probability);
cv::Mat CoordinateImage(const cv::Mat& coordinates_mm,
                        const ForestObject& object);

}  // namespace posesynth

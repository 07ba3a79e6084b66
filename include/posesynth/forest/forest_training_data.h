#pragma once

#include <string>
#include <vector>

#include "posesynth/core/rng.h"
#include "posesynth/forest/training_set.h"
#include "posesynth/io/bop_dataset.h"

namespace posesynth {

// How training pixels are drawn from a BOP split (Brachmann et al. 2014,
// Sec. 3.1 and 5: pixels of the objects with their object coordinates, and
// background pixels of the clutter around them).
struct TrainingDataOptions {
  std::string split = "train";
  std::vector<int> obj_ids;  // the forest's objects; empty: all of models_info
  // Per image: at most this many visible pixels of each annotated instance
  // and this many background pixels, drawn without replacement.
  int object_pixels_per_image = 1000;
  int background_pixels_per_image = 1000;
  // The leaves count more: per image up to this many pixels of each instance
  // and of the background, the structure's pixels included
  // (TrainingSet::leaf_pixels holds the rest). At most the counts above:
  // the leaves count the structure's pixels only.
  int leaf_object_pixels_per_image = 0;
  int leaf_background_pixels_per_image = 0;
  // Images of the split used (evenly spread); 0: all.
  int max_images = 0;
  // Meshes rendered for the ground-truth coordinates are decimated to at
  // most this many triangles (0: full meshes).
  int max_render_triangles = 0;
  // The filters of the images the features will probe: those of the
  // forest's ForestParameters::probe_smoothing.
  ProbeSmoothing probe_smoothing;
  int num_threads = 0;  // 0: OpenMP's default; the set does not depend on it
  bool show_progress = true;
};

// Reads the split's frames (rgb, depth, scene_gt, mask_visib) and labels
// their pixels: a pixel belongs to instance i of obj_id when it lies in
// mask_visib of i, the renderer draws instance i there at its ground-truth
// pose (the front-most annotated object), and it has depth; its object
// coordinate is the rendered surface point. Pixels inside no visible mask
// and with depth are background. Image k draws the structure's pixels from
// rng.Fork(k) and the leaves' further pixels from rng.Fork(k).Fork(1): the
// structure's pixels do not depend on the leaf counts.
// Throws posesynth::Error naming the file at fault, or when an object is
// not in models_info.json or no image has depth.
TrainingSet BuildTrainingSet(const BopDataset& dataset,
                             const TrainingDataOptions& options,
                             const Rng& rng);

// The forest's objects for obj_ids (empty: all of models_info), with the
// boxes of models_info.json.
std::vector<ForestObject> ForestObjectsOf(const BopDataset& dataset,
                                          const std::vector<int>& obj_ids);

// The frames (scene_id, im_id) of a split, in order, at most max_images of
// them spread evenly (0: all).
std::vector<std::pair<int, int>> SplitImages(const BopDataset& dataset,
                                             const std::string& split,
                                             int max_images);

}  // namespace posesynth

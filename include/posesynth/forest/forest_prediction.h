#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace posesynth {

// What the forest of Brachmann et al. 2014 says about one object in one
// image (Krull et al. 2015, Sec. 2.1 and Fig. 2b). All images have the size
// of the input image.
struct ObjectPrediction {
  int obj_id = 0;
  // p(c | pixel): the trees' class distributions combined into one object
  // probability, CV_32FC1 in [0, 1].
  cv::Mat probability;
  // Per tree t: p_t(c | pixel), CV_32FC1 (the channel "tree giving the highest
  // object probability" of the CNN energy reads it).
  std::vector<cv::Mat> tree_probability;
  // Per tree t: the object coordinate of the leaf's largest mode for this
  // object, CV_32FC3 in mm in the object's frame; NaN in all three channels
  // where the leaf holds no mode for the object (or the pixel has no depth).
  std::vector<cv::Mat> tree_coordinates_mm;

  int num_trees() const { return static_cast<int>(tree_coordinates_mm.size()); }

  // The trees' coordinates combined into one (Krull et al. 2015, Fig. 2b
  // and Sec. 3.2): at pixel (x, y), the coordinate of the tree with the
  // highest p_t(c | pixel) among the trees that hold a mode there (all trees
  // count as equally likely when tree_probability is absent); NaN when none
  // does.
  cv::Vec3f CombinedCoordinateMm(int x, int y) const;
  // CombinedCoordinateMm at every pixel, CV_32FC3.
  cv::Mat CombinedCoordinatesMm() const;
};

// The forest's output for a whole RGB-D image, one entry per object it knows.
struct ForestPrediction {
  std::vector<ObjectPrediction> objects;

  // Throws posesynth::Error when the forest was not trained for obj_id.
  const ObjectPrediction& ForObject(int obj_id) const;
  // The bytes its images hold: 4 + 16 per tree per pixel and object, so
  // 16 MB per object of a 3-tree forest at 640x480 (for a program that keeps
  // many predictions to say what it needs before memory runs out).
  size_t ImageBytes() const;
};

}  // namespace posesynth

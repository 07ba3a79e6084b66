#pragma once

#include <Eigen/Core>
#include <vector>

#include "posesynth/core/rng.h"
#include "posesynth/energy/energy.h"

namespace posesynth {

// The pixel-triplet sampler of Brachmann et al. 2014 (Sec. 3.3): the first
// pixel drawn with probability proportional to the forest's object
// probability p(c | pixel); the other two uniformly in the disc of radius
//   r_px = radius_diameters * f * diameter_mm / depth_mm(first pixel),
//   f = (fx + fy) / 2,
// around it (the object's projected size at that depth). Each pixel gets the
// coordinates of one tree drawn uniformly, and is paired with its camera
// point from the depth image. A pixel without depth or without that tree's
// coordinate (NaN) fails the draw; so do pixels closer than
// min_separation_px to another pixel of the triplet.
//
// Satisfies the Sampler of HypothesisRansac for RigidTransformEstimator.
class CorrespondenceSampler {
 public:
  // Throws posesynth::Error when the observation's images are missing or of
  // different sizes.
  CorrespondenceSampler(const Observation& observation, double radius_diameters,
                        double min_separation_px);

  // False when no pixel has object probability > 0, depth and a coordinate.
  bool empty() const { return cumulative_probability_.empty(); }

  bool Sample(Rng& rng, std::vector<Eigen::Vector3d>* object_points_mm,
              std::vector<Eigen::Vector3d>* camera_points_mm);

  // One correspondence drawn as the first of a triplet: the pixel ~
  // p(c | pixel), one tree's coordinates drawn uniformly. False when that
  // tree has none there.
  bool SampleOne(Rng& rng, Eigen::Vector3d* object_mm,
                 Eigen::Vector3d* camera_mm) const;

 private:
  // Object and camera point of pixel (col, row) under tree `tree`; false
  // when outside the image or missing.
  bool Correspondence(int col, int row, int tree, Eigen::Vector3d* object_mm,
                      Eigen::Vector3d* camera_mm) const;
  // A pixel ~ p(c | pixel): the inverse of the cumulative distribution.
  void DrawPixel(Rng& rng, int* col, int* row) const;

  const Observation& observation_;
  double radius_diameters_;
  double min_separation_px_;
  std::vector<int> pixels_;  // row * width + col, with p > 0 and depth
  std::vector<double> cumulative_probability_;
};

}  // namespace posesynth

#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "posesynth/core/rng.h"

namespace posesynth {

// Photographs as the surfaces of generated scenes (tables, walls, boxes)
// and as the backdrop behind them: the real textures that physically based
// training renders put where a procedural pattern would be. Surfaces are
// rendered white, so that the renderer's colour is the shading alone, and
// textured afterwards from the render's object coordinates:
//   colour(p) = albedo * photo(u(p), v(p)) * shading(p),
// with (u, v) the object-coordinate point X(p) (mm) projected on the plane
// of its dominant normal axis (a box face, a table) and divided by the
// texture's size in mm, the photo repeated mirrored beyond its border.
class PhotoTextures {
 public:
  // Reads every image file (.jpg, .jpeg, .png, .webp) of `paths` (files or
  // directories, not recursive), each resized so that its longer side is at
  // most max_side_px. Throws posesynth::Error naming a path that does not
  // exist or a file that does not decode, and when no image is found.
  explicit PhotoTextures(const std::vector<std::string>& paths,
                         int max_side_px = 512);

  int size() const { return static_cast<int>(photos_.size()); }
  const cv::Mat& photo(int index) const { return photos_.at(index); }

  // A random crop of a random photo at width x height (CV_8UC3).
  cv::Mat RandomBackdrop(int width, int height, Rng& rng) const;

  // Textures the pixels of `bgr` (CV_8UC3) where `mask` (CV_8UC1) is set:
  // each becomes photo(index) sampled at the pixel's object coordinates
  // (CV_32FC3, mm) as above, with a texture size of size_mm, times the
  // pixel's grey level / 255 (the shading of a white surface) and by
  // albedo (the surface's reflectance relative to the photograph's).
  void Apply(int index, double size_mm, double albedo,
             const cv::Mat& object_coordinates_mm, const cv::Mat& mask,
             cv::Mat* bgr) const;

 private:
  std::vector<cv::Mat> photos_;
};

}  // namespace posesynth

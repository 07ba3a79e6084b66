#pragma once

#include <opencv2/core.hpp>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/render/renderer.h"

namespace posesynth {

// The window rule shared by both energies (Krull et al. 2015, Sec. 3.3,
// after Brachmann et al. 2014): a square in the image plane centred at the
// projection of the object's centre t, with side the projected diameter,
//   side_px = f * diameter_mm / t_z,   f = (fx + fy) / 2,
// rendered and cut out at min(round(side_px), max_output_px) pixels a side.
// A pose behind the camera or with t_z < 1 mm gives an empty window
// (output size 0).
RenderWindow ObjectWindow(const Camera& camera, const Pose& pose,
                          double diameter_mm, int max_output_px);

// The image pixel (col, row) that output pixel (out_col, out_row) of the
// window samples: the pixel nearest to the point given below (it may lie
// outside the image).
cv::Point WindowSamplePixel(const RenderWindow& window, int out_col,
                            int out_row);

// The window's part of an image, resampled to the window's output size by
// nearest neighbour (so depth and labels are never blended across edges):
// output pixel (col, row) takes the image pixel nearest to
//   x = x0 - 0.5 + (col + 0.5) * width / output_width   (same for y),
// the points at which the renderer samples the window. Pixels outside the
// image get `outside` in every channel.
cv::Mat CutOut(const cv::Mat& image, const RenderWindow& window,
               double outside);

}  // namespace posesynth

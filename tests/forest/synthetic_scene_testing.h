#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "posesynth/core/rng.h"
#include "posesynth/forest/forest_parameters.h"
#include "posesynth/forest/forest_prediction.h"
#include "posesynth/forest/training_set.h"

namespace posesynth {
namespace testing {

// A ray-cast RGB-D image of textured spheres in front of a textured wall,
// with the ground truth the forest should predict: per pixel the index of
// the visible sphere (-1 = background) and its object coordinate.
struct SyntheticScene {
  cv::Mat bgr;             // CV_8UC3
  cv::Mat depth_mm;        // CV_32FC1
  cv::Mat object;          // CV_32SC1, -1 background
  cv::Mat coordinates_mm;  // CV_32FC3, object frame
};

// Sphere k has radius kSphereRadiusMm[k]; its colour changes smoothly with
// the object coordinate, in a different range for each sphere.
inline constexpr int kNumSyntheticObjects = 2;
inline constexpr float kSphereRadiusMm[kNumSyntheticObjects] = {60.0f, 45.0f};

// A width x height scene with both spheres at random places and depths in
// [600, 1000] mm, in front of a wall at 1200 mm. The spheres keep the
// camera's orientation (their frame axes are the camera's): where a pixel
// lies on a sphere's silhouette then determines its object coordinate, which
// the depth-normalised features must recover at every distance.
SyntheticScene MakeSyntheticScene(int width, int height, Rng* rng);

// The objects of the spheres (ids 1 and 2, boxes of the spheres).
std::vector<ForestObject> SyntheticObjects();

// A CI-sized forest for these scenes: the paper's 3 trees and 5x5x5 grid,
// fewer features and a smaller offset range (the images have a focal length
// of 160 px instead of Kinect's 575, so 6 px*m span about the same 37 mm as
// 20 px*m there).
ForestParameters SmallForestParameters();

// Whether two predictions are bit for bit the same (NaN included).
bool SamePrediction(const ForestPrediction& a, const ForestPrediction& b);

// All object pixels of the scenes and as many random background pixels,
// their images filtered by `smoothing`.
TrainingSet MakeSyntheticTrainingSet(
    const std::vector<SyntheticScene>& scenes, Rng* rng,
    const ProbeSmoothing& smoothing = ProbeSmoothing());

}  // namespace testing
}  // namespace posesynth

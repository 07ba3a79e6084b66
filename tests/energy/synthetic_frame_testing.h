#pragma once

// A generated RGB-D frame for the energy and estimate tests: an LM-O model
// rendered at a known pose in front of a wall, optionally partly hidden by a
// second model in front of it, with Gaussian depth noise, and "exact"
// forest predictions (object coordinates rendered at the true pose on the
// visible pixels, probability = visible mask), optionally corrupted by
// outlier coordinates.

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"
#include "posesynth/core/se3.h"
#include "posesynth/energy/energy.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/render/renderer.h"

namespace posesynth {
namespace testing {

struct SyntheticFrameOptions {
  int obj_id = 1;
  int occluder_obj_id = 0;  // 0: no occluder
  // The occluder's centre relative to the object's, in mm (camera frame).
  Eigen::Vector3d occluder_offset_mm = Eigen::Vector3d(60, 0, -150);
  double depth_noise_mm = 1.5;
  double wall_depth_mm = 1000.0;
  // Fraction of the object's pixels whose predicted coordinates (of every
  // tree) are replaced by uniform points in the object's bounding box.
  double outlier_fraction = 0.0;
  int num_trees = 3;
  uint64_t seed = 1;
};

struct SyntheticFrame {
  Camera camera;
  ObjectModel model;
  Pose truth;
  cv::Mat depth_mm;
  cv::Mat visible_mask;  // CV_8UC1, 255 on the visible object pixels
  int mask_px_all = 0;   // object pixels without the occluder
  ObjectPrediction prediction;

  Observation observation() const {
    Observation o;
    o.camera = &camera;
    o.depth_mm = &depth_mm;
    o.prediction = &prediction;
    o.model = &model;
    return o;
  }
  double visible_fraction() const {
    return mask_px_all > 0 ? cv::countNonZero(visible_mask) /
                                 static_cast<double>(mask_px_all)
                           : 0.0;
  }
};

inline ObjectModel LoadLmoModel(int obj_id) {
  static const BopDataset dataset(POSESYNTH_SOURCE_DIR "/data/lmo");
  return dataset.LoadModel(obj_id);
}

// A 320x240 Kinect-like camera (LM-O's intrinsics halved).
inline Camera TestCamera() {
  return Camera(286.2057, 286.7852, 162.3806, 120.7745, 320, 240);
}

inline Pose TestTruthPose() {
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.3, 1.0, 0.2).normalized()) *
       Eigen::AngleAxisd(2.2, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return Pose(rotation, Eigen::Vector3d(25.0, -15.0, 650.0));
}

// A start for the refinement tests: truth rotated by angle_deg about a
// random axis (applied on the left, in the camera frame) and moved by
// offset_mm in a random direction.
inline Pose PerturbedPose(const Pose& truth, double angle_deg, double offset_mm,
                          Rng* rng) {
  const Eigen::Vector3d axis =
      Eigen::Vector3d(rng->Gaussian(), rng->Gaussian(), rng->Gaussian())
          .normalized();
  const Eigen::Vector3d direction =
      Eigen::Vector3d(rng->Gaussian(), rng->Gaussian(), rng->Gaussian())
          .normalized();
  return Pose(SO3Exp(angle_deg * M_PI / 180.0 * axis) * truth.rotation(),
              truth.translation_mm() + offset_mm * direction);
}

inline SyntheticFrame MakeSyntheticFrame(const SyntheticFrameOptions& options,
                                         const Pose& truth = TestTruthPose()) {
  SyntheticFrame frame;
  frame.camera = TestCamera();
  frame.model = LoadLmoModel(options.obj_id);
  frame.truth = truth;
  Rng rng(options.seed);

  Renderer renderer(frame.camera.width(), frame.camera.height());
  std::vector<RenderObject> objects;
  objects.push_back({renderer.AddMesh(frame.model.mesh), truth, 1});
  const RenderOutput alone = renderer.Render(frame.camera, objects);
  frame.mask_px_all = cv::countNonZero(alone.label == 1);
  if (options.occluder_obj_id > 0) {
    const ObjectModel occluder = LoadLmoModel(options.occluder_obj_id);
    const Pose occluder_pose(
        Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY()).toRotationMatrix(),
        truth.translation_mm() + options.occluder_offset_mm);
    objects.push_back({renderer.AddMesh(occluder.mesh), occluder_pose, 2});
  }
  const RenderOutput render = renderer.Render(frame.camera, objects);

  const int width = frame.camera.width(), height = frame.camera.height();
  frame.depth_mm = cv::Mat(height, width, CV_32FC1);
  frame.visible_mask = cv::Mat::zeros(height, width, CV_8UC1);
  frame.prediction.obj_id = options.obj_id;
  frame.prediction.probability = cv::Mat::zeros(height, width, CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int t = 0; t < options.num_trees; ++t) {
    frame.prediction.tree_coordinates_mm.push_back(
        cv::Mat(height, width, CV_32FC3, cv::Scalar::all(nan)));
    frame.prediction.tree_probability.push_back(
        cv::Mat::zeros(height, width, CV_32FC1));
  }
  const Eigen::Vector3d box_min = frame.model.info.min_mm;
  const Eigen::Vector3d box_size = frame.model.info.size_mm;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const uint16_t label = render.label.at<uint16_t>(row, col);
      const float depth = label != 0
                              ? render.depth_mm.at<float>(row, col)
                              : static_cast<float>(options.wall_depth_mm);
      frame.depth_mm.at<float>(row, col) =
          static_cast<float>(depth + rng.Gaussian(0.0, options.depth_noise_mm));
      if (label != 1) continue;
      frame.visible_mask.at<uint8_t>(row, col) = 255;
      frame.prediction.probability.at<float>(row, col) = 1.0f;
      const cv::Vec3f y = render.object_coordinates_mm.at<cv::Vec3f>(row, col);
      // An outlier pixel: every tree predicts a wrong coordinate there.
      const bool outlier = rng.Uniform() < options.outlier_fraction;
      for (int t = 0; t < options.num_trees; ++t) {
        frame.prediction.tree_probability[t].at<float>(row, col) = 1.0f;
        cv::Vec3f predicted = y;
        if (outlier) {
          for (int k = 0; k < 3; ++k) {
            predicted[k] =
                static_cast<float>(box_min[k] + rng.Uniform() * box_size[k]);
          }
        }
        frame.prediction.tree_coordinates_mm[t].at<cv::Vec3f>(row, col) =
            predicted;
      }
    }
  }
  return frame;
}

}  // namespace testing
}  // namespace posesynth

#include "synthetic_scene_testing.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

namespace posesynth {
namespace testing {
namespace {

constexpr float kWallDepthMm = 1200.0f;
constexpr float kFocalPx = 160.0f;

cv::Vec3b SphereColor(int object, const Eigen::Vector3f& coordinates) {
  // A smooth colour gradient over the surface, as a textured object has:
  // each channel follows one object axis, in [130, 250] for sphere 0 and
  // [10, 130] for sphere 1.
  const float base = object == 0 ? 190.0f : 70.0f;
  const Eigen::Vector3f c =
      base + 60.0f * coordinates.array() / kSphereRadiusMm[object];
  return cv::Vec3b(static_cast<uint8_t>(c.x()), static_cast<uint8_t>(c.y()),
                   static_cast<uint8_t>(c.z()));
}

cv::Vec3b WallColor(float x_mm, float y_mm) {
  const int cx = static_cast<int>(std::floor(x_mm / 70.0f));
  const int cy = static_cast<int>(std::floor(y_mm / 70.0f));
  const int v = ((cx * 7 + cy * 13) % 5 + 5) % 5;
  return cv::Vec3b(static_cast<uint8_t>(60 + 40 * v),
                   static_cast<uint8_t>(200 - 30 * v),
                   static_cast<uint8_t>(100 + 20 * ((v * 3) % 5)));
}

bool SameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::vector<ForestObject> SyntheticObjects() {
  std::vector<ForestObject> objects;
  for (int k = 0; k < kNumSyntheticObjects; ++k) {
    ForestObject object;
    object.obj_id = k + 1;
    object.box_min_mm = Eigen::Vector3f::Constant(-kSphereRadiusMm[k]);
    object.box_size_mm = Eigen::Vector3f::Constant(2.0f * kSphereRadiusMm[k]);
    objects.push_back(object);
  }
  return objects;
}

SyntheticScene MakeSyntheticScene(int width, int height, Rng* rng) {
  SyntheticScene scene;
  scene.bgr.create(height, width, CV_8UC3);
  scene.depth_mm.create(height, width, CV_32FC1);
  scene.object.create(height, width, CV_32SC1);
  scene.coordinates_mm = cv::Mat(height, width, CV_32FC3, cv::Scalar(0, 0, 0));
  const float cx = 0.5f * (width - 1), cy = 0.5f * (height - 1);
  Eigen::Vector3f centers[kNumSyntheticObjects];
  Eigen::Matrix3f rotations[kNumSyntheticObjects];
  for (int k = 0; k < kNumSyntheticObjects; ++k) {
    const float z = static_cast<float>(rng->Uniform(600.0, 1000.0));
    // Keep the spheres apart: left and right half of the image.
    const float u = static_cast<float>(
        rng->Uniform(k == 0 ? 0.2 : 0.6, k == 0 ? 0.4 : 0.8) * width);
    const float v = static_cast<float>(rng->Uniform(0.3, 0.7) * height);
    centers[k] =
        Eigen::Vector3f((u - cx) * z / kFocalPx, (v - cy) * z / kFocalPx, z);
    rotations[k] = Eigen::Matrix3f::Identity();
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Eigen::Vector3f ray((x - cx) / kFocalPx, (y - cy) / kFocalPx, 1.0f);
      float best_t = kWallDepthMm;
      int best_object = -1;
      for (int k = 0; k < kNumSyntheticObjects; ++k) {
        // |t ray - c|^2 = r^2, nearest root.
        const float a = ray.squaredNorm();
        const float b = -2.0f * ray.dot(centers[k]);
        const float c =
            centers[k].squaredNorm() - kSphereRadiusMm[k] * kSphereRadiusMm[k];
        const float discriminant = b * b - 4.0f * a * c;
        if (discriminant < 0.0f) continue;
        const float t = (-b - std::sqrt(discriminant)) / (2.0f * a);
        if (t > 0.0f && t < best_t) {
          best_t = t;
          best_object = k;
        }
      }
      const Eigen::Vector3f point = best_t * ray;
      scene.depth_mm.at<float>(y, x) = point.z();
      scene.object.at<int>(y, x) = best_object;
      if (best_object < 0) {
        scene.bgr.at<cv::Vec3b>(y, x) = WallColor(point.x(), point.y());
      } else {
        const Eigen::Vector3f coordinates =
            rotations[best_object].transpose() * (point - centers[best_object]);
        scene.coordinates_mm.at<cv::Vec3f>(y, x) =
            cv::Vec3f(coordinates.x(), coordinates.y(), coordinates.z());
        scene.bgr.at<cv::Vec3b>(y, x) = SphereColor(best_object, coordinates);
      }
    }
  }
  return scene;
}

bool SamePrediction(const ForestPrediction& a, const ForestPrediction& b) {
  if (a.objects.size() != b.objects.size()) return false;
  for (size_t k = 0; k < a.objects.size(); ++k) {
    const ObjectPrediction& pa = a.objects[k];
    const ObjectPrediction& pb = b.objects[k];
    if (pa.obj_id != pb.obj_id || !SameBits(pa.probability, pb.probability) ||
        pa.num_trees() != pb.num_trees()) {
      return false;
    }
    for (int t = 0; t < pa.num_trees(); ++t) {
      if (!SameBits(pa.tree_probability[t], pb.tree_probability[t]) ||
          !SameBits(pa.tree_coordinates_mm[t], pb.tree_coordinates_mm[t])) {
        return false;
      }
    }
  }
  return true;
}

ForestParameters SmallForestParameters() {
  ForestParameters parameters;
  parameters.num_trees = 3;
  parameters.max_depth = 20;
  parameters.min_samples_per_node = 10;
  parameters.features_per_node = 100;
  parameters.max_offset_pxm = 6.0;
  return parameters;
}

TrainingSet MakeSyntheticTrainingSet(const std::vector<SyntheticScene>& scenes,
                                     Rng* rng,
                                     const ProbeSmoothing& smoothing) {
  TrainingSet set;
  set.objects = SyntheticObjects();
  for (size_t i = 0; i < scenes.size(); ++i) {
    const SyntheticScene& scene = scenes[i];
    set.images.emplace_back(scene.bgr, scene.depth_mm, smoothing);
    std::vector<TrainingPixel> background;
    int num_object_pixels = 0;
    for (int y = 0; y < scene.bgr.rows; ++y) {
      for (int x = 0; x < scene.bgr.cols; ++x) {
        TrainingPixel pixel;
        pixel.image = static_cast<int32_t>(i);
        pixel.x = static_cast<int16_t>(x);
        pixel.y = static_cast<int16_t>(y);
        pixel.object = static_cast<int16_t>(scene.object.at<int>(y, x));
        if (pixel.object < 0) {
          background.push_back(pixel);
          continue;
        }
        const cv::Vec3f c = scene.coordinates_mm.at<cv::Vec3f>(y, x);
        for (int a = 0; a < 3; ++a) pixel.coordinates_mm[a] = c[a];
        set.pixels.push_back(pixel);
        ++num_object_pixels;
      }
    }
    for (int j = 0; j < num_object_pixels && !background.empty(); ++j) {
      const int pick =
          rng->UniformInt(0, static_cast<int>(background.size()) - 1);
      set.pixels.push_back(background[pick]);
    }
  }
  return set;
}

}  // namespace testing
}  // namespace posesynth

#include "view_planning.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "posesynth/core/random_rotation.h"

namespace posesynth {
namespace generation {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// The rotation (object or world to camera) of a camera at `center` looking
// at `target` with image "down" along -up; rolled by roll_rad about its axis.
Eigen::Matrix3d LookAt(const Eigen::Vector3d& center,
                       const Eigen::Vector3d& target, const Eigen::Vector3d& up,
                       double roll_rad) {
  const Eigen::Vector3d z = (target - center).normalized();
  Eigen::Vector3d y = -up - (-up).dot(z) * z;
  if (y.norm() < 1e-6) {  // looking along up: any image orientation
    y = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(z) * z;
    if (y.norm() < 1e-6) y = Eigen::Vector3d::UnitY() - z.y() * z;
  }
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d rotation;
  rotation.row(0) = x;
  rotation.row(1) = y;
  rotation.row(2) = z;
  return Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ())
             .toRotationMatrix() *
         rotation;
}

// Unit vector at azimuth, elevation (radians) about the z axis.
Eigen::Vector3d SphereDirection(double azimuth, double elevation) {
  return Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                         std::cos(elevation) * std::sin(azimuth),
                         std::sin(elevation));
}

double SampleElevation(double min_deg, double max_deg, Rng& rng) {
  // Uniform on the sphere's zone: sin(elevation) uniform.
  const double s =
      rng.Uniform(std::sin(min_deg * kDegToRad), std::sin(max_deg * kDegToRad));
  return std::asin(std::clamp(s, -1.0, 1.0));
}

}  // namespace

ImagePlan PlanTrainImage(const GeneratorConfig& config,
                         const MeshLibrary& library, int target, Rng& rng) {
  const TrainSplitConfig& train = config.train;
  const Camera& camera = config.camera;
  ImagePlan plan;
  const double distance =
      rng.Uniform(train.min_distance_mm, train.max_distance_mm);
  const double azimuth = rng.Uniform(0, 2 * M_PI);
  const double elevation =
      SampleElevation(train.min_elevation_deg, train.max_elevation_deg, rng);
  const double inplane =
      rng.Uniform(-train.max_inplane_deg, train.max_inplane_deg) * kDegToRad;
  const Eigen::Vector3d center = distance * SphereDirection(azimuth, elevation);
  const Eigen::Matrix3d rotation = LookAt(center, Eigen::Vector3d::Zero(),
                                          Eigen::Vector3d::UnitZ(), inplane);
  // Off-centre by up to a quarter of the half field of view.
  Eigen::Vector3d t(0, 0, distance);
  t.x() +=
      distance * rng.Uniform(-0.25, 0.25) * camera.width() / (2 * camera.fx());
  t.y() +=
      distance * rng.Uniform(-0.25, 0.25) * camera.height() / (2 * camera.fy());
  const SceneMesh& object = library.meshes[target];
  plan.placements.push_back({target, Pose(rotation, t), 1});
  plan.num_instances = 1;

  // Background plane, facing the camera within 35 degrees.
  const double far_mm = t.z() + object.radius_mm;
  const double plane_depth = far_mm + rng.Uniform(100.0, 800.0);
  const Eigen::Vector3d ray = t.normalized();
  Eigen::Vector3d normal =
      -ray +
      std::tan(rng.Uniform(0, 35) * kDegToRad) *
          Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), 0).normalized();
  normal.normalize();
  plan.placements.push_back(
      {Pick(library.planes, rng),
       Pose(RotationWithNormal(normal, rng), ray * plane_depth / ray.z()),
       kBackgroundLabel});

  // Clutter between the object and the plane, anywhere in the image.
  const int clutter =
      rng.UniformInt(train.min_clutter_objects, train.max_clutter_objects);
  for (int i = 0; i < clutter && !library.distractors.empty(); ++i) {
    const int index = Pick(library.distractors, rng);
    const double r = library.meshes[index].radius_mm;
    const double low = far_mm + r, high = plane_depth;
    const double z = high > low ? rng.Uniform(low, high) : low;
    const Eigen::Vector2d pixel(rng.Uniform(-0.1, 1.1) * camera.width(),
                                rng.Uniform(-0.1, 1.1) * camera.height());
    plan.placements.push_back(
        {index, Pose(RandomRotation(rng), camera.BackProject(pixel, z)),
         static_cast<uint16_t>(2 + i)});
  }
  return plan;
}

ImagePlan PlanTestImage(const GeneratorConfig& config, const TableScene& scene,
                        Rng& rng) {
  const TestSplitConfig& test = config.test;
  const Camera& camera = config.camera;
  const double half_fov =
      std::min(std::atan(camera.width() / (2 * camera.fx())),
               std::atan(camera.height() / (2 * camera.fy())));
  const double fit_mm = 0.7 * scene.radius_mm / std::tan(half_fov);
  const double distance = std::max(
      fit_mm,
      rng.Uniform(test.min_camera_distance_mm, test.max_camera_distance_mm));
  // Lower cameras see objects behind one another: the occlusion level
  // shrinks the elevation range towards its minimum,
  //   max' = min + (max - min) / (1 + occlusion_level).
  const double max_elevation_deg =
      test.elevation_follows_occlusion
          ? test.min_elevation_deg +
                (test.max_elevation_deg - test.min_elevation_deg) /
                    (1.0 + std::max(0.0, test.occlusion_level))
          : test.max_elevation_deg;
  const double elevation =
      SampleElevation(test.min_elevation_deg, max_elevation_deg, rng);
  const Eigen::Vector3d target(rng.Gaussian(0, 0.15 * scene.radius_mm),
                               rng.Gaussian(0, 0.15 * scene.radius_mm),
                               rng.Uniform(0, 50));
  const Eigen::Vector3d center =
      target + distance * SphereDirection(rng.Uniform(0, 2 * M_PI), elevation);
  const Eigen::Matrix3d rotation = LookAt(
      center, target, Eigen::Vector3d::UnitZ(), rng.Gaussian(0, 5 * kDegToRad));
  const Pose world_to_camera(rotation, -rotation * center);
  ImagePlan plan;
  plan.num_instances = scene.num_targets;
  for (Placement p : scene.objects) {
    p.pose = world_to_camera * p.pose;
    plan.placements.push_back(p);
  }
  return plan;
}

}  // namespace generation
}  // namespace posesynth

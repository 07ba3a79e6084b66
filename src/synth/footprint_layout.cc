#include "footprint_layout.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "posesynth/core/random_rotation.h"
#include "posesynth/core/se3.h"
#include "posesynth/synth/resting_pose.h"

namespace posesynth {
namespace generation {

namespace {

constexpr double kUprightStartProbability = 0.7;

// The convex hull of the mesh at `pose` projected onto the table z = 0.
std::vector<cv::Point2f> Footprint(const Mesh& mesh, const Pose& pose) {
  std::vector<cv::Point2f> points;
  points.reserve(mesh.vertices_mm.size());
  for (const Eigen::Vector3f& v : mesh.vertices_mm) {
    const Eigen::Vector3d w = pose * v.cast<double>();
    points.emplace_back(static_cast<float>(w.x()), static_cast<float>(w.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(points, hull);
  return hull;
}

// Whether two convex polygons come closer than margin_mm: by the separating
// axis theorem they are apart iff, along the normal of some edge of either,
// their projections leave a gap of at least the margin.
bool Overlaps(const std::vector<cv::Point2f>& a,
              const std::vector<cv::Point2f>& b, double margin_mm = 2.0) {
  for (const std::vector<cv::Point2f>* polygon : {&a, &b}) {
    const size_t n = polygon->size();
    for (size_t i = 0; i < n; ++i) {
      const cv::Point2f e = (*polygon)[(i + 1) % n] - (*polygon)[i];
      const double length = std::hypot(e.x, e.y);
      if (length < 1e-9) continue;
      const double nx = -e.y / length, ny = e.x / length;
      double a_min = 1e30, a_max = -1e30, b_min = 1e30, b_max = -1e30;
      for (const cv::Point2f& p : a) {
        a_min = std::min(a_min, nx * p.x + ny * p.y);
        a_max = std::max(a_max, nx * p.x + ny * p.y);
      }
      for (const cv::Point2f& p : b) {
        b_min = std::min(b_min, nx * p.x + ny * p.y);
        b_max = std::max(b_max, nx * p.x + ny * p.y);
      }
      if (a_max + margin_mm <= b_min || b_max + margin_mm <= a_min) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

TableScene ArrangeTable(const GeneratorConfig& config,
                        const MeshLibrary& library, Rng& rng) {
  const TestSplitConfig& test = config.test;
  std::vector<int> chosen = library.targets;
  const int num_targets = test.targets_per_scene < 0
                              ? static_cast<int>(chosen.size())
                              : std::min<int>(test.targets_per_scene,
                                              static_cast<int>(chosen.size()));
  std::shuffle(chosen.begin(), chosen.end(), rng.engine());
  chosen.resize(num_targets);
  std::sort(chosen.begin(), chosen.end());
  for (int i = 0;
       i < test.distractors_per_scene && !library.distractors.empty(); ++i) {
    chosen.push_back(Pick(library.distractors, rng));
  }
  const bool photos = library.textures != nullptr;
  for (int i = 0; photos && i < test.photo_boxes_per_scene; ++i) {
    chosen.push_back(Pick(library.white_boxes, rng));
  }

  struct Candidate {
    Pose pose;  // resting, footprint centred at the origin
    std::vector<cv::Point2f> footprint;
  };
  std::vector<Candidate> candidates;
  double total_area = 0.0;
  for (int index : chosen) {
    const SceneMesh& m = library.meshes[index];
    // BOP models are scanned standing on a turntable (z up): most objects
    // start near upright, the others anywhere, then topple to rest.
    Eigen::Matrix3d start = RandomRotation(rng);
    if (rng.Uniform() < kUprightStartProbability) {
      start = SO3Exp(
          Eigen::Vector3d(rng.Gaussian(0, 0.15), rng.Gaussian(0, 0.15), 0.0));
    }
    const Eigen::Matrix3d resting =
        Eigen::AngleAxisd(rng.Uniform(0, 2 * M_PI), Eigen::Vector3d::UnitZ())
            .toRotationMatrix() *
        RestingRotation(m.mesh, m.center_of_mass, start);
    double z_min = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3f& v : m.mesh.vertices_mm) {
      z_min = std::min(z_min, (resting * v.cast<double>()).z());
    }
    Pose pose(resting, Eigen::Vector3d(0, 0, -z_min));
    std::vector<cv::Point2f> hull = Footprint(m.mesh, pose);
    const cv::Moments moments = cv::moments(hull);
    const double area = std::max(1.0, moments.m00);
    const Eigen::Vector3d centre(moments.m10 / area, moments.m01 / area, 0.0);
    pose = Pose(resting, pose.translation_mm() - centre);
    for (cv::Point2f& p : hull) {
      p -= cv::Point2f(static_cast<float>(centre.x()),
                       static_cast<float>(centre.y()));
    }
    total_area += area;
    candidates.push_back({pose, hull});
  }

  const double density =
      std::clamp(0.15 + 0.45 * test.occlusion_level, 0.05, 0.7);
  TableScene scene;
  scene.num_targets = num_targets;
  scene.radius_mm = std::sqrt(total_area / (M_PI * density));
  std::vector<std::vector<cv::Point2f>> placed;
  for (size_t i = 0; i < chosen.size(); ++i) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 400 == 0) scene.radius_mm *= 1.05;
      const double r = scene.radius_mm * std::sqrt(rng.Uniform());
      const double phi = rng.Uniform(0, 2 * M_PI);
      const cv::Point2f offset(static_cast<float>(r * std::cos(phi)),
                               static_cast<float>(r * std::sin(phi)));
      std::vector<cv::Point2f> footprint = candidates[i].footprint;
      for (cv::Point2f& p : footprint) p += offset;
      const bool free = std::none_of(
          placed.begin(), placed.end(),
          [&](const auto& other) { return Overlaps(footprint, other); });
      if (!free) continue;
      placed.push_back(footprint);
      const Pose& resting = candidates[i].pose;
      scene.objects.push_back(
          {chosen[i],
           Pose(resting.rotation(), resting.translation_mm() +
                                        Eigen::Vector3d(offset.x, offset.y, 0)),
           static_cast<uint16_t>(i + 1)});
      break;
    }
  }
  // A photograph on a white surface, of random size.
  auto textured = [&](Placement placement) {
    placement.texture = rng.UniformInt(0, library.textures->size() - 1);
    placement.texture_mm =
        rng.Uniform(config.min_texture_mm, config.max_texture_mm);
    placement.albedo = rng.Uniform(config.min_texture_albedo, 1.0);
    return placement;
  };
  if (photos) {
    for (Placement& placement : scene.objects) {
      if (std::count(library.white_boxes.begin(), library.white_boxes.end(),
                     placement.library_index)) {
        placement = textured(placement);
      }
    }
  }
  // The table: a textured plane under everything, random spin. (Without
  // photographs the plane is drawn before the spin, as before photographs
  // existed, so that those tables stay what they were for a seed.)
  if (photos) {
    const Pose table(RotationWithNormal(Eigen::Vector3d::UnitZ(), rng),
                     Eigen::Vector3d::Zero());
    scene.objects.push_back(
        textured({library.white_plane, table, kBackgroundLabel}));
  } else {
    const int plane = Pick(library.planes, rng);
    scene.objects.push_back(
        {plane,
         Pose(RotationWithNormal(Eigen::Vector3d::UnitZ(), rng),
              Eigen::Vector3d::Zero()),
         kBackgroundLabel});
  }
  // Walls: vertical photographs facing the table's centre.
  for (int w = 0; photos && w < test.walls_per_scene; ++w) {
    const double phi = rng.Uniform(0, 2 * M_PI);
    const Eigen::Vector3d outward(std::cos(phi), std::sin(phi), 0.0);
    const double distance =
        rng.Uniform(test.min_wall_distance_mm, test.max_wall_distance_mm);
    scene.objects.push_back(
        textured({library.white_plane,
                  Pose(RotationWithNormal(-outward, rng), distance * outward),
                  static_cast<uint16_t>(kBackgroundLabel - 1 - w)}));
  }
  return scene;
}

}  // namespace generation
}  // namespace posesynth

#include "posesynth/synth/dataset_generator.h"

#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "posesynth/core/atomic_file.h"
#include "posesynth/core/error.h"
#include "posesynth/core/progress_bar.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/se3.h"
#include "posesynth/io/bop_camera.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_scene.h"
#include "posesynth/io/image_io.h"
#include "posesynth/io/mesh.h"
#include "posesynth/io/models_info.h"
#include "posesynth/render/renderer.h"
#include "posesynth/synth/photo_textures.h"
#include "posesynth/synth/primitive_meshes.h"
#include "posesynth/synth/resting_pose.h"

namespace posesynth {
namespace {

namespace fs = std::filesystem;

constexpr uint64_t kSceneStride = 100000;     // rng streams per scene
constexpr uint64_t kPoolStream = 1ULL << 62;  // primitives and textures
constexpr uint16_t kBackgroundLabel = 65535;  // planes: never an instance
// Walls take the labels below the table's; never an instance.
constexpr float kPlaneSizeMm = 4000.0f;
constexpr int kPlaneCells = 128;
constexpr double kDegToRad = M_PI / 180.0;
constexpr double kUprightStartProbability = 0.7;

// A mesh the generator can place, with what placing it needs.
struct SceneMesh {
  int obj_id = 0;  // 0 for generated distractors and planes
  Mesh mesh;
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  double radius_mm = 0.0;  // of the bounding sphere about the origin
};

// Every mesh of a run, in upload order: targets, distractors, planes.
struct MeshLibrary {
  std::vector<SceneMesh> meshes;
  std::vector<int> targets;      // indices into meshes
  std::vector<int> distractors;  // real distractor models and primitives
  std::vector<int> planes;
  ModelsInfo target_info;
  // With GeneratorConfig::texture_paths: the photographs, a white plane and
  // white boxes to be textured with them.
  std::unique_ptr<PhotoTextures> textures;
  int white_plane = -1;
  std::vector<int> white_boxes;
};

// Every vertex white: the render's colour is then the shading alone.
Mesh Whitened(Mesh mesh) {
  for (Eigen::Vector3f& color : mesh.colors) color.setOnes();
  return mesh;
}

SceneMesh MakeSceneMesh(int obj_id, Mesh mesh, int max_triangles) {
  SceneMesh m;
  m.obj_id = obj_id;
  m.mesh = max_triangles > 0 ? Decimate(mesh, max_triangles) : std::move(mesh);
  m.center_of_mass = CenterOfMass(m.mesh);
  for (const Eigen::Vector3f& v : m.mesh.vertices_mm) {
    m.radius_mm = std::max(m.radius_mm, static_cast<double>(v.norm()));
  }
  return m;
}

MeshLibrary LoadLibrary(const GeneratorConfig& config, const Rng& rng) {
  MeshLibrary library;
  if (config.models_root.empty()) {
    throw Error("GeneratorConfig: models_root is empty");
  }
  BopDataset targets_root(config.models_root);
  const ModelsInfo& info = targets_root.models_info();
  std::vector<int> obj_ids = config.obj_ids;
  if (obj_ids.empty()) {
    for (const auto& entry : info) obj_ids.push_back(entry.first);
  }
  for (int obj_id : obj_ids) {
    if (!info.count(obj_id)) {
      throw Error(config.models_root + "/models/models_info.json: no object " +
                  std::to_string(obj_id));
    }
    library.target_info[obj_id] = info.at(obj_id);
    library.targets.push_back(static_cast<int>(library.meshes.size()));
    library.meshes.push_back(
        MakeSceneMesh(obj_id, ReadMesh(targets_root.ModelPath(obj_id)),
                      config.max_render_triangles));
  }
  for (const std::string& root : config.distractor_roots) {
    BopDataset distractor_root(root);
    for (const auto& entry : distractor_root.models_info()) {
      library.distractors.push_back(static_cast<int>(library.meshes.size()));
      library.meshes.push_back(
          MakeSceneMesh(0, ReadMesh(distractor_root.ModelPath(entry.first)),
                        config.max_render_triangles));
    }
  }
  Rng pool = rng.Fork(kPoolStream);
  for (int i = 0; i < config.num_primitives; ++i) {
    library.distractors.push_back(static_cast<int>(library.meshes.size()));
    library.meshes.push_back(MakeSceneMesh(0, MakeRandomPrimitive(pool), 0));
  }
  for (int i = 0; i < std::max(1, config.num_background_textures); ++i) {
    library.planes.push_back(static_cast<int>(library.meshes.size()));
    library.meshes.push_back(MakeSceneMesh(
        0, MakeTexturedPlane(kPlaneSizeMm, kPlaneCells, pool), 0));
  }
  if (!config.texture_paths.empty()) {
    library.textures = std::make_unique<PhotoTextures>(config.texture_paths);
    library.white_plane = static_cast<int>(library.meshes.size());
    library.meshes.push_back(MakeSceneMesh(
        0, Whitened(MakeTexturedPlane(kPlaneSizeMm, kPlaneCells, pool)), 0));
    // Books, boxes and screens: edges 40-450 mm, 16 sizes.
    for (int i = 0; i < 16; ++i) {
      const Eigen::Vector3f size(static_cast<float>(pool.Uniform(40, 450)),
                                 static_cast<float>(pool.Uniform(40, 450)),
                                 static_cast<float>(pool.Uniform(20, 350)));
      library.white_boxes.push_back(static_cast<int>(library.meshes.size()));
      library.meshes.push_back(MakeSceneMesh(
          0, Whitened(MakeBox(size, Eigen::Vector3f::Ones(), pool)), 0));
    }
  }
  return library;
}

// One object in an image: a library mesh at a pose in the camera frame.
struct Placement {
  int library_index = 0;
  Pose pose;  // object to camera (or to world, before the camera is chosen)
  uint16_t label = 0;
  int texture = -1;  // PhotoTextures index, or -1: the mesh's own colours
  double texture_mm = 0.0;
  double albedo = 1.0;
};

// What one image shows; instances are the first num_instances placements,
// labelled 1..num_instances.
struct ImagePlan {
  int scene_id = 0;
  int im_id = 0;
  std::vector<Placement> placements;
  int num_instances = 0;
};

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

int Pick(const std::vector<int>& items, Rng& rng) {
  return items[rng.UniformInt(0, static_cast<int>(items.size()) - 1)];
}

// A rotation whose third column (the plane's normal) is `normal`, with a
// random spin about it.
Eigen::Matrix3d RotationWithNormal(const Eigen::Vector3d& normal, Rng& rng) {
  const Eigen::Matrix3d align =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal)
          .toRotationMatrix();
  return align *
         Eigen::AngleAxisd(rng.Uniform(0, 2 * M_PI), Eigen::Vector3d::UnitZ())
             .toRotationMatrix();
}

// Train image: the target alone at a pose from the view sphere, clutter
// behind it, a textured plane behind everything.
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

// A test scene: objects resting on the table z = 0 (world frame, z up).
struct TableScene {
  std::vector<Placement> objects;  // poses object to world; targets first
  int num_targets = 0;
  double radius_mm = 0.0;  // of the disc that holds the footprints
};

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

// Targets and distractors in stable resting poses (RestingRotation from a
// random rotation, random yaw), sitting on the plane, with footprints
// (convex hulls of the projections onto the table) that do not overlap, so
// no two objects interpenetrate. The footprints fill a fraction
// 0.15 + 0.45 occlusion_level (at most 0.7) of their disc: denser tables
// occlude more.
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

// Test image: a camera above the table looking at its centre (jittered),
// far enough for the central 70% of the disc of objects to fit the
// narrower field of view (objects at the rim may be cut by the border).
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

// The box [x, y, w, h] of the pixels where mask is set; -1s when empty.
std::array<int, 4> MaskBox(const cv::Mat& mask) {
  if (cv::countNonZero(mask) == 0) return {-1, -1, -1, -1};
  const cv::Rect r = cv::boundingRect(mask);
  return {r.x, r.y, r.width, r.height};
}

// BOP's bbox_obj: the box of the whole projected silhouette, including what
// lies outside the image (the extremes of the projected vertices in front of
// the camera, rounded to pixel centres).
std::array<int, 4> ProjectedBox(const Mesh& mesh, const Pose& pose,
                                const Camera& camera) {
  double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
  for (const Eigen::Vector3f& v : mesh.vertices_mm) {
    const Eigen::Vector3d p = pose * v.cast<double>();
    if (p.z() <= 10.0) continue;
    const Eigen::Vector2d uv = camera.Project(p);
    u0 = std::min(u0, uv.x());
    v0 = std::min(v0, uv.y());
    u1 = std::max(u1, uv.x());
    v1 = std::max(v1, uv.y());
  }
  if (u0 > u1) return {-1, -1, -1, -1};
  const int x0 = static_cast<int>(std::lround(u0));
  const int y0 = static_cast<int>(std::lround(v0));
  return {x0, y0, static_cast<int>(std::lround(u1)) - x0 + 1,
          static_cast<int>(std::lround(v1)) - y0 + 1};
}

// A smooth random colour image for pixels where nothing was rendered.
cv::Mat RandomBackdrop(int width, int height, Rng& rng) {
  cv::Mat small(std::max(2, height / 24), std::max(2, width / 24), CV_8UC3);
  for (int y = 0; y < small.rows; ++y) {
    for (int x = 0; x < small.cols; ++x) {
      small.at<cv::Vec3b>(y, x) =
          cv::Vec3b(rng.UniformInt(0, 255), rng.UniformInt(0, 255),
                    rng.UniformInt(0, 255));
    }
  }
  cv::Mat out;
  cv::resize(small, out, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  return out;
}

// What one rendered image contributes to its scene's JSON files.
struct ImageRecord {
  std::vector<GroundTruthInstance> gt;
  std::vector<InstanceInfo> info;
};

std::string ImageName(const std::string& dir, int im_id) {
  char name[32];
  std::snprintf(name, sizeof(name), "/%06d.png", im_id);
  return dir + name;
}

std::string MaskName(const std::string& dir, int im_id, int instance) {
  char name[40];
  std::snprintf(name, sizeof(name), "/%06d_%06d.png", im_id, instance);
  return dir + name;
}

std::string SceneDir(const std::string& root, const std::string& split,
                     int scene_id) {
  char name[16];
  std::snprintf(name, sizeof(name), "%06d", scene_id);
  return root + "/" + split + "/" + name;
}

// Renders, degrades and writes one image: rgb, depth, mask, mask_visib.
ImageRecord RenderImage(const GeneratorConfig& config,
                        const MeshLibrary& library,
                        const std::vector<int>& mesh_ids, Renderer& renderer,
                        const ImagePlan& plan, const std::string& scene_dir,
                        Rng& rng) {
  const Camera& camera = config.camera;
  std::vector<RenderObject> objects;
  for (const Placement& p : plan.placements) {
    objects.push_back({mesh_ids[p.library_index], p.pose, p.label});
  }
  const ShadingOptions shading = RandomShading(config.color, rng);
  RenderOutput scene = renderer.Render(camera, objects, shading);

  // Depth as the sensor measures it.
  cv::Mat depth_mm;
  if (config.depth_noise) {
    const KinectNoiseModel kinect(config.kinect);
    std::vector<RenderObject> from_projector = objects;
    for (RenderObject& o : from_projector) {
      o.pose = kinect.ProjectorFromCamera() * o.pose;
    }
    const cv::Mat projector_depth =
        renderer.Render(camera, from_projector, shading).depth_mm;
    const cv::Mat shadow =
        kinect.ShadowMask(scene.depth_mm, projector_depth, camera);
    depth_mm = kinect.Apply(scene.depth_mm, shadow, camera, rng);
  } else {
    depth_mm = scene.depth_mm.clone();
    depth_mm.setTo(0.0f, depth_mm > config.kinect.max_range_mm);
  }

  // Colour: rendered surfaces (photographs on the white ones) over a
  // random backdrop, then the sensor.
  for (const Placement& p : plan.placements) {
    if (p.texture < 0) continue;
    library.textures->Apply(p.texture, p.texture_mm, p.albedo,
                            scene.object_coordinates_mm, scene.label == p.label,
                            &scene.color);
  }
  cv::Mat rgb = library.textures
                    ? library.textures->RandomBackdrop(camera.width(),
                                                       camera.height(), rng)
                    : RandomBackdrop(camera.width(), camera.height(), rng);
  scene.color.copyTo(rgb, scene.depth_mm > 0);
  if (config.color_noise) rgb = ApplyColorNoise(rgb, config.color, rng);
  WriteColorImage(ImageName(scene_dir + "/rgb", plan.im_id), rgb);
  WriteDepthImage(ImageName(scene_dir + "/depth", plan.im_id), depth_mm,
                  config.depth_scale);

  ImageRecord record;
  for (int i = 0; i < plan.num_instances; ++i) {
    const Placement& p = plan.placements[i];
    const RenderOutput alone = renderer.Render(camera, {objects[i]}, shading);
    const cv::Mat mask = alone.label > 0;
    const cv::Mat mask_visib = scene.label == p.label;
    WriteMaskImage(MaskName(scene_dir + "/mask", plan.im_id, i), mask);
    WriteMaskImage(MaskName(scene_dir + "/mask_visib", plan.im_id, i),
                   mask_visib);
    InstanceInfo info;
    info.bbox_obj =
        ProjectedBox(library.meshes[p.library_index].mesh, p.pose, camera);
    info.bbox_visib = MaskBox(mask_visib);
    info.px_count_all = cv::countNonZero(mask);
    info.px_count_valid = cv::countNonZero(cv::Mat(mask & (depth_mm > 0)));
    info.px_count_visib = cv::countNonZero(mask_visib);
    info.visib_fract = info.px_count_all > 0
                           ? double(info.px_count_visib) / info.px_count_all
                           : 0.0;
    record.gt.push_back({library.meshes[p.library_index].obj_id, p.pose});
    record.info.push_back(info);
  }
  return record;
}

// Copies the file from onto to whole or not at all: into to + ".partial",
// then renamed onto to.
void CopyFileAtomically(const std::string& from, const std::string& to) {
  const std::string partial = to + ".partial";
  std::error_code error;
  fs::copy_file(from, partial, fs::copy_options::overwrite_existing, error);
  if (!error) fs::rename(partial, to, error);
  if (error) {
    fs::remove(partial, error);
    throw Error(from + ": cannot be copied to " + to);
  }
}

// models/ (and models_eval/) of the targets, models_info.json, camera.json.
void WriteDatasetFiles(const GeneratorConfig& config,
                       const MeshLibrary& library,
                       const std::string& output_root) {
  const BopDataset source(config.models_root);
  std::error_code error;
  fs::create_directories(output_root + "/models", error);
  if (error) throw Error(output_root + "/models: " + error.message());
  const bool has_eval = fs::is_directory(config.models_root + "/models_eval");
  if (has_eval) fs::create_directories(output_root + "/models_eval", error);
  const BopDataset target(output_root);
  for (const auto& entry : library.target_info) {
    const std::string from = source.ModelPath(entry.first);
    const std::string to = target.ModelPath(entry.first);
    CopyFileAtomically(from, to);
    if (has_eval) {
      const std::string eval_from = source.EvalModelPath(entry.first);
      CopyFileAtomically(eval_from,
                         output_root + "/models_eval/" +
                             fs::path(eval_from).filename().string());
    }
  }
  WriteModelsInfo(output_root + "/models/models_info.json",
                  library.target_info);
  if (has_eval) {
    WriteModelsInfo(output_root + "/models_eval/models_info.json",
                    library.target_info);
  }
  WriteCameraJson(output_root + "/camera.json", config.camera,
                  config.depth_scale);
}

void CheckConfig(const GeneratorConfig& config) {
  if (config.images_per_scene < 1 ||
      config.images_per_scene >= static_cast<int>(kSceneStride) - 1) {
    throw Error("GeneratorConfig: images_per_scene must be in [1, 99998]");
  }
  if (config.num_scenes < 1)
    throw Error("GeneratorConfig: num_scenes must be >= 1");
  if (config.depth_scale <= 0)
    throw Error("GeneratorConfig: depth_scale must be > 0");
  if (config.train.min_distance_mm <= 0 ||
      config.train.max_distance_mm < config.train.min_distance_mm) {
    throw Error("GeneratorConfig: train distances must satisfy 0 < min <= max");
  }
  if (config.test.min_camera_distance_mm <= 0 ||
      config.test.max_camera_distance_mm < config.test.min_camera_distance_mm) {
    throw Error("GeneratorConfig: test distances must satisfy 0 < min <= max");
  }
  if (config.train.min_clutter_objects < 0 ||
      config.train.max_clutter_objects < config.train.min_clutter_objects) {
    throw Error("GeneratorConfig: clutter counts must satisfy 0 <= min <= max");
  }
  if (!(config.min_texture_mm > 0) ||
      !(config.min_texture_albedo > 0 && config.min_texture_albedo <= 1) ||
      config.max_texture_mm < config.min_texture_mm ||
      config.test.walls_per_scene < 0 || config.test.walls_per_scene > 100 ||
      config.test.photo_boxes_per_scene < 0 ||
      !(config.test.min_wall_distance_mm > 0) ||
      config.test.max_wall_distance_mm < config.test.min_wall_distance_mm) {
    throw Error(
        "GeneratorConfig: photo textures need 0 < min_texture_albedo <= 1, 0 < "
        "min_texture_mm <= "
        "max_texture_mm, 0 <= walls_per_scene <= 100, photo_boxes_per_scene "
        ">= 0 and 0 < min_wall_distance_mm <= max_wall_distance_mm");
  }
  if (!(config.color.min_saturation_scale >= 0.0 &&
        config.color.min_saturation_scale <= 1.0)) {
    throw Error("GeneratorConfig: min_saturation_scale must lie in [0, 1]");
  }
}

// Renders the plans in parallel (one renderer per thread) and writes the
// images and each scene's JSON files.
GenerationSummary RenderPlans(const GeneratorConfig& config,
                              const MeshLibrary& library,
                              const std::vector<ImagePlan>& plans,
                              const std::string& output_root,
                              const std::string& split, const Rng& rng,
                              const char* label) {
  std::vector<ImageRecord> records(plans.size());
  std::unique_ptr<ProgressBar> progress;
  if (config.show_progress) {
    progress = std::make_unique<ProgressBar>(static_cast<int64_t>(plans.size()),
                                             label, "img");
  }
  // A scene written over an older one is refused by readers until it is
  // whole again: its scene_camera.json goes first, and is written last.
  for (const ImagePlan& plan : plans) {
    std::error_code ignored;
    fs::remove(
        SceneDir(output_root, split, plan.scene_id) + "/scene_camera.json",
        ignored);
  }
  std::string error;
  std::mutex error_mutex;
  const int threads =
      config.num_threads > 0 ? config.num_threads : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
  {
    std::unique_ptr<Renderer> renderer;
    std::vector<int> mesh_ids;
    try {
      renderer = std::make_unique<Renderer>(config.camera.width(),
                                            config.camera.height());
      for (const SceneMesh& m : library.meshes) {
        mesh_ids.push_back(renderer->AddMesh(m.mesh));
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(error_mutex);
      error = e.what();
    }
#pragma omp for schedule(dynamic, 1)
    for (int64_t i = 0; i < static_cast<int64_t>(plans.size()); ++i) {
      if (!renderer) continue;
      {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error.empty()) continue;
      }
      const ImagePlan& plan = plans[i];
      try {
        Rng image_rng =
            rng.Fork(static_cast<uint64_t>(plan.scene_id) * kSceneStride + 1 +
                     plan.im_id);
        // The planning draws came first from this stream; a second fork
        // keeps the rendering draws independent of them.
        Rng render_rng = image_rng.Fork(1);
        records[i] = RenderImage(config, library, mesh_ids, *renderer, plan,
                                 SceneDir(output_root, split, plan.scene_id),
                                 render_rng);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = e.what();
      }
      if (progress) progress->Advance();
    }
  }
  if (!error.empty()) throw Error(error);

  GenerationSummary summary;
  std::map<int, SceneGroundTruth> gt;
  std::map<int, SceneCameras> cameras;
  std::map<int, SceneGroundTruthInfo> info;
  for (size_t i = 0; i < plans.size(); ++i) {
    const ImagePlan& plan = plans[i];
    gt[plan.scene_id][plan.im_id] = records[i].gt;
    info[plan.scene_id][plan.im_id] = records[i].info;
    CameraRecord camera;
    camera.cam_K = config.camera.BopK();
    camera.depth_scale = config.depth_scale;
    cameras[plan.scene_id][plan.im_id] = camera;
    for (const InstanceInfo& instance : records[i].info) {
      summary.visib_fract.push_back(instance.visib_fract);
    }
  }
  // Each file is written whole or not at all (WriteFileAtomically), and
  // scene_camera.json, which a reader needs first, comes last: a run killed
  // before it leaves a scene that every reader refuses ("scene_camera.json:
  // file missing"), never one read without its ground truth.
  for (const auto& entry : gt) {
    const std::string dir = SceneDir(output_root, split, entry.first);
    WriteSceneGroundTruth(dir + "/scene_gt.json", entry.second);
    WriteSceneGroundTruthInfo(dir + "/scene_gt_info.json", info[entry.first]);
    WriteSceneCameras(dir + "/scene_camera.json", cameras[entry.first]);
  }
  summary.num_scenes = static_cast<int>(gt.size());
  summary.num_images = static_cast<int>(plans.size());
  return summary;
}

}  // namespace

Camera KinectCamera(int width, int height) {
  if (width <= 0 || height <= 0) {
    throw Error("KinectCamera: image size must be positive");
  }
  const double sx = width / 640.0, sy = height / 480.0;
  return Camera(572.4114 * sx, 573.57043 * sy, (325.2611 + 0.5) * sx - 0.5,
                (242.04899 + 0.5) * sy - 0.5, width, height);
}

GenerationSummary GenerateTrainSplit(const GeneratorConfig& config,
                                     const std::string& output_root,
                                     const Rng& rng, const std::string& split) {
  CheckConfig(config);
  const MeshLibrary library = LoadLibrary(config, rng);
  WriteDatasetFiles(config, library, output_root);
  std::vector<ImagePlan> plans;
  for (int target : library.targets) {
    const int scene_id = library.meshes[target].obj_id;
    for (int k = 0; k < config.images_per_scene; ++k) {
      Rng image_rng =
          rng.Fork(static_cast<uint64_t>(scene_id) * kSceneStride + 1 + k);
      ImagePlan plan = PlanTrainImage(config, library, target, image_rng);
      plan.scene_id = scene_id;
      plan.im_id = k;
      plans.push_back(std::move(plan));
    }
  }
  return RenderPlans(config, library, plans, output_root, split, rng,
                     "generating train split");
}

GenerationSummary GenerateTestSplit(const GeneratorConfig& config,
                                    const std::string& output_root,
                                    const Rng& rng, const std::string& split) {
  CheckConfig(config);
  const MeshLibrary library = LoadLibrary(config, rng);
  WriteDatasetFiles(config, library, output_root);
  std::vector<ImagePlan> plans;
  for (int scene_id = 0; scene_id < config.num_scenes; ++scene_id) {
    Rng scene_rng = rng.Fork(static_cast<uint64_t>(scene_id) * kSceneStride);
    const TableScene scene = ArrangeTable(config, library, scene_rng);
    for (int k = 0; k < config.images_per_scene; ++k) {
      Rng image_rng =
          rng.Fork(static_cast<uint64_t>(scene_id) * kSceneStride + 1 + k);
      ImagePlan plan = PlanTestImage(config, scene, image_rng);
      plan.scene_id = scene_id;
      plan.im_id = k;
      plans.push_back(std::move(plan));
    }
  }
  return RenderPlans(config, library, plans, output_root, split, rng,
                     "generating test split");
}

}  // namespace posesynth

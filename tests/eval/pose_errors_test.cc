#include "posesynth/eval/pose_errors.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "posesynth/core/error.h"
#include "posesynth/core/random_rotation.h"
#include "posesynth/core/rng.h"
#include "posesynth/io/bop_dataset.h"
#include "posesynth/io/bop_scene.h"

namespace posesynth {
namespace {

const std::string kLmo = POSESYNTH_SOURCE_DIR "/data/lmo";

ObjectModel PointModel(const std::vector<Eigen::Vector3f>& points,
                       double diameter_mm) {
  ObjectModel model;
  model.obj_id = 1;
  model.mesh.vertices_mm = points;
  model.info.diameter_mm = diameter_mm;
  return model;
}

Pose Translation(double x, double y, double z) {
  return Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, z));
}

Pose RotationAbout(const Eigen::Vector3d& axis, double angle_rad,
                   const Eigen::Vector3d& point_on_axis) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  return Pose(rotation, point_on_axis - rotation * point_on_axis);
}

// A truth pose in front of the camera.
const Pose kTruth(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())
                      .toRotationMatrix(),
                  Eigen::Vector3d(30, -20, 800));

// Four points 10 mm apart (nearest neighbours are unambiguous for small
// offsets).
const std::vector<Eigen::Vector3f> kTetrahedron = {
    {0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};

TEST(PoseErrorsTest, PureTranslationGivesItsLengthForEveryDistance) {
  const PoseErrors errors(PointModel(kTetrahedron, 14.142));
  // |(0.3, 0.4, 1.2)| = 1.3 exactly; offsetting in the camera frame.
  const Pose estimate = Translation(0.3, 0.4, 1.2) * kTruth;
  EXPECT_NEAR(errors.AddMm(estimate, kTruth), 1.3, 1e-12);
  EXPECT_NEAR(errors.AddsMm(estimate, kTruth), 1.3, 1e-12);
  EXPECT_NEAR(errors.MssdMm(estimate, kTruth), 1.3, 1e-12);
  EXPECT_NEAR(PoseErrors::TranslationErrorMm(estimate, kTruth), 1.3, 1e-12);
  EXPECT_NEAR(PoseErrors::RotationErrorDeg(estimate, kTruth), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(errors.AddMm(kTruth, kTruth), 0.0);
  EXPECT_NEAR(errors.AddsMm(kTruth, kTruth), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(errors.MssdMm(kTruth, kTruth), 0.0);
}

// Rotation by theta about the z axis through the centroid c = (5, 5, 0) of
// four points at distance r = 5 from it, plus one point on the axis: each
// off-axis point moves 2 r sin(theta / 2), the axis point not at all.
TEST(PoseErrorsTest, RotationAboutAnAxisThroughTheCentroid) {
  const std::vector<Eigen::Vector3f> points = {
      {10, 5, 0}, {5, 10, 0}, {0, 5, 0}, {5, 0, 0}, {5, 5, 7}};
  const PoseErrors errors(PointModel(points, 20.0));
  const double theta = 0.3;
  const Pose rotation_in_object =
      RotationAbout(Eigen::Vector3d::UnitZ(), theta, Eigen::Vector3d(5, 5, 0));
  const Pose estimate = kTruth * rotation_in_object;
  const double moved = 2.0 * 5.0 * std::sin(theta / 2.0);
  EXPECT_NEAR(errors.AddMm(estimate, kTruth), 4.0 * moved / 5.0, 1e-9);
  EXPECT_NEAR(errors.MssdMm(estimate, kTruth), moved, 1e-9);
  EXPECT_NEAR(PoseErrors::RotationErrorDeg(estimate, kTruth),
              theta * 180.0 / M_PI, 1e-9);
  // t_e - t_g = R_g (c - R c), |c - R c| = 2 |c| sin(theta / 2).
  EXPECT_NEAR(PoseErrors::TranslationErrorMm(estimate, kTruth),
              2.0 * std::sqrt(50.0) * std::sin(theta / 2.0), 1e-9);
  // Near pi the rotation error stays exact.
  const Pose flipped =
      kTruth * RotationAbout(Eigen::Vector3d(1, 1, 0), M_PI - 1e-7,
                             Eigen::Vector3d::Zero());
  EXPECT_NEAR(PoseErrors::RotationErrorDeg(flipped, kTruth),
              180.0 - 1e-7 * 180.0 / M_PI, 1e-4);
}

// Camera fx = fy = 500; all points at depth 1000 (z = 0 in the object, truth
// at z = 1000) shifted by 2 mm in x project 500 * 2 / 1000 = 1 px apart.
TEST(PoseErrorsTest, MspdInPixelsWithAKnownCamera) {
  const std::vector<Eigen::Vector3f> points = {
      {0, 0, 0}, {40, 0, 0}, {0, 40, 0}, {-30, 10, 0}};
  const PoseErrors errors(PointModel(points, 60.0));
  const Camera camera(500, 500, 320, 240, 640, 480);
  const Pose truth = Translation(0, 0, 1000);
  EXPECT_NEAR(errors.MspdPx(Translation(2, 0, 1000), truth, camera), 1.0,
              1e-12);
  // Moving along the optical axis to z = 2000 halves every offset from the
  // principal point; the largest is that of (40, 0) and (0, 40): 500 * 40 /
  // 1000 / 2 = 10 px.
  EXPECT_NEAR(errors.MspdPx(Translation(0, 0, 2000), truth, camera), 10.0,
              1e-12);
  // The projection agrees with Camera::Project.
  const Pose estimate = Translation(3, -1, 990);
  double max_px = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector3d x = p.cast<double>();
    max_px = std::max(
        max_px,
        (camera.Project(estimate * x) - camera.Project(truth * x)).norm());
  }
  EXPECT_NEAR(errors.MspdPx(estimate, truth, camera), max_px, 1e-9);
}

// The paper's criterion at 10% of the diameter, on both sides.
TEST(PoseErrorsTest, IsCorrectAtTenPercentOfTheDiameter) {
  const PoseErrors errors(PointModel(kTetrahedron, 100.0));
  EXPECT_FALSE(errors.uses_adds());
  EXPECT_DOUBLE_EQ(errors.diameter_mm(), 100.0);
  EXPECT_TRUE(errors.IsCorrect(Translation(0, 9.9, 0) * kTruth, kTruth));
  EXPECT_FALSE(errors.IsCorrect(Translation(0, 10.1, 0) * kTruth, kTruth));
  EXPECT_TRUE(errors.IsCorrect(Translation(0, 10.1, 0) * kTruth, kTruth, 0.2));
  EXPECT_DOUBLE_EQ(
      errors.CriterionErrorMm(Translation(0, 10.1, 0) * kTruth, kTruth), 10.1);
}

// A symmetric model is judged by ADD-S: two points swapped by a rotation of
// pi about z have ADD = their distance but ADD-S = MSSD = 0.
TEST(PoseErrorsTest, SymmetricModelUsesAddS) {
  ObjectModel model = PointModel({{-20, 0, 0}, {20, 0, 0}}, 40.0);
  const Pose swap =
      RotationAbout(Eigen::Vector3d::UnitZ(), M_PI, Eigen::Vector3d::Zero());
  model.info.symmetries_discrete = {swap};
  const PoseErrors errors(model);
  EXPECT_TRUE(errors.uses_adds());
  const Pose estimate = kTruth * swap;
  EXPECT_NEAR(errors.AddMm(estimate, kTruth), 40.0, 1e-9);
  EXPECT_NEAR(errors.AddsMm(estimate, kTruth), 0.0, 1e-9);
  EXPECT_NEAR(errors.MssdMm(estimate, kTruth), 0.0, 1e-9);
  EXPECT_TRUE(errors.IsCorrect(estimate, kTruth));
}

// ADD-S with the k-d tree equals the toolkit's definition computed by brute
// force: for every vertex in the ground-truth pose, the nearest vertex in the
// estimated pose (not the reverse direction, which differs here).
TEST(PoseErrorsTest, AddSMatchesBruteForceInTheToolkitsDirection) {
  Rng rng(7);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 300; ++i) {
    // An irregular cloud: dense in a corner, sparse elsewhere.
    const double scale = i < 200 ? 5.0 : 60.0;
    points.emplace_back(rng.Uniform(0, scale), rng.Uniform(0, scale),
                        rng.Uniform(0, scale / 3));
  }
  const PoseErrors errors(PointModel(points, 90.0));
  for (int trial = 0; trial < 5; ++trial) {
    const Pose estimate =
        Pose(RandomRotation(rng),
             Eigen::Vector3d(rng.Uniform(-20, 20), rng.Uniform(-20, 20),
                             rng.Uniform(-20, 20))) *
        kTruth;
    double forward = 0.0, backward = 0.0;
    for (const auto& x : points) {
      double nearest_forward = 1e300, nearest_backward = 1e300;
      for (const auto& y : points) {
        const Eigen::Vector3d gx = kTruth * Eigen::Vector3d(x.cast<double>());
        const Eigen::Vector3d ey = estimate * Eigen::Vector3d(y.cast<double>());
        nearest_forward = std::min(nearest_forward, (gx - ey).norm());
        const Eigen::Vector3d ex = estimate * Eigen::Vector3d(x.cast<double>());
        const Eigen::Vector3d gy = kTruth * Eigen::Vector3d(y.cast<double>());
        nearest_backward = std::min(nearest_backward, (ex - gy).norm());
      }
      forward += nearest_forward;
      backward += nearest_backward;
    }
    forward /= points.size();
    backward /= points.size();
    EXPECT_NEAR(errors.AddsMm(estimate, kTruth), forward, 1e-9 * forward);
    EXPECT_GT(std::abs(forward - backward), 1e-6);
  }
}

// The real LM-O egg box (obj 10) with its discrete symmetry from
// models_info.json: estimate = truth * S is far by ADD, but right by ADD-S
// and MSSD (and so correct by the paper's criterion).
TEST(PoseErrorsTest, EggboxWithItsDiscreteSymmetry) {
  const BopDataset dataset(kLmo);
  const ObjectModel eggbox = dataset.LoadEvalModel(10);
  ASSERT_EQ(eggbox.info.symmetries_discrete.size(), 1u);
  const PoseErrors errors(eggbox);
  EXPECT_TRUE(errors.uses_adds());
  EXPECT_EQ(errors.symmetries().size(), 2u);
  EXPECT_EQ(errors.num_vertices(),
            static_cast<int>(eggbox.mesh.vertices_mm.size()));

  const SceneGroundTruth gt =
      ReadSceneGroundTruth(kLmo + "/test/000002/scene_gt.json");
  const Pose truth = gt.at(8).at(5).pose;
  ASSERT_EQ(gt.at(8).at(5).obj_id, 10);
  const Pose estimate = truth * eggbox.info.symmetries_discrete[0];
  const double diameter = errors.diameter_mm();
  EXPECT_NEAR(diameter, 164.628, 1e-9);
  EXPECT_GT(errors.AddMm(estimate, truth), 0.25 * diameter);
  EXPECT_LT(errors.AddsMm(estimate, truth), 0.03 * diameter);
  EXPECT_LT(errors.MssdMm(estimate, truth), 1e-9);
  const Camera camera = Camera::FromBop(
      {572.4114, 0.0, 325.2611, 0.0, 573.57043, 242.04899, 0.0, 0.0, 1.0}, 640,
      480);
  EXPECT_LT(errors.MspdPx(estimate, truth, camera), 1e-6);
  EXPECT_GT(PoseErrors::RotationErrorDeg(estimate, truth), 170.0);
  EXPECT_TRUE(errors.IsCorrect(estimate, truth));
  // ADD-S is lenient (a shift along the rows of egg cups finds other
  // vertices nearby), but an estimate one diameter away is wrong.
  const Pose far = Translation(diameter, 0, 0) * truth;
  EXPECT_GT(errors.AddsMm(far, truth), 0.1 * diameter);
  EXPECT_FALSE(errors.IsCorrect(far, truth));
}

// A cylinder (radius 30 mm, height 50 mm) with a continuous symmetry about
// the z axis through offset o: any rotation about that axis has MSSD at most
// the chord of half a discretisation step, 2 r sin(pi / 315 / 2), while ADD
// is large.
TEST(PoseErrorsTest, CylinderWithAContinuousSymmetry) {
  const Eigen::Vector3d offset(10, -5, 0);
  ObjectModel model;
  model.obj_id = 3;
  const double radius = 30.0;
  for (int ring = 0; ring <= 5; ++ring) {
    for (int k = 0; k < 72; ++k) {
      const double angle = 2.0 * M_PI * k / 72.0;
      model.mesh.vertices_mm.emplace_back(offset.x() + radius * std::cos(angle),
                                          offset.y() + radius * std::sin(angle),
                                          10.0 * ring);
    }
  }
  model.info.diameter_mm = std::hypot(2 * radius, 50.0);
  ContinuousSymmetry axis;
  axis.axis = Eigen::Vector3d::UnitZ();
  axis.offset_mm = offset;
  model.info.symmetries_continuous = {axis};
  const PoseErrors errors(model);
  EXPECT_EQ(errors.symmetries().size(), 315u);
  EXPECT_TRUE(errors.uses_adds());

  const double bound = 2.0 * radius * std::sin(M_PI / 315.0 / 2.0);
  for (double angle_rad : {0.7, 2.0, -2.9}) {
    const Pose estimate =
        kTruth * RotationAbout(Eigen::Vector3d::UnitZ(), angle_rad, offset);
    EXPECT_LE(errors.MssdMm(estimate, kTruth), bound + 1e-9) << angle_rad;
    EXPECT_GT(errors.AddMm(estimate, kTruth), 0.5 * radius) << angle_rad;
    EXPECT_TRUE(errors.IsCorrect(estimate, kTruth));
  }
  // A rotation about a parallel axis through the origin is no symmetry.
  const Pose off_axis = kTruth * RotationAbout(Eigen::Vector3d::UnitZ(), 2.0,
                                               Eigen::Vector3d::Zero());
  EXPECT_GT(errors.MssdMm(off_axis, kTruth), 10.0);
}

TEST(PoseErrorsTest, RejectsModelsWithoutVerticesOrDiameter) {
  EXPECT_THROW(PoseErrors(PointModel({}, 10.0)), Error);
  EXPECT_THROW(PoseErrors(PointModel(kTetrahedron, 0.0)), Error);
}

}  // namespace
}  // namespace posesynth

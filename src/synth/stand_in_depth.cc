#include "posesynth/synth/stand_in_depth.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

namespace {

// The least-squares plane through points (columns): the normal is the
// eigenvector of the smallest eigenvalue of their scatter matrix, turned to
// the camera's side (n . c < 0 for the centroid c, the camera at 0).
SupportPlane LeastSquaresPlane(const Eigen::Matrix3Xd& points) {
  const Eigen::Vector3d centroid = points.rowwise().mean();
  const Eigen::Matrix3Xd centred = points.colwise() - centroid;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(
      centred * centred.transpose());
  // Eigenvalues ascending: a plane needs the middle one well above zero.
  const Eigen::Vector3d spread = solver.eigenvalues();
  if (!(spread[1] > 1e-9 * spread[2]) || !(spread[2] > 0.0)) {
    throw Error(
        "FitSupportPlane: the objects are collinear; no plane is defined");
  }
  SupportPlane plane;
  plane.normal = solver.eigenvectors().col(0).normalized();
  if (plane.normal.dot(centroid) > 0.0) plane.normal = -plane.normal;
  plane.offset_mm = plane.normal.dot(centroid);
  plane.center_mm = centroid;
  return plane;
}

}  // namespace

SupportPlane FitSupportPlane(const std::vector<Eigen::Matrix3Xd>& objects_mm) {
  const int n = static_cast<int>(objects_mm.size());
  if (n < 3) {
    throw Error("FitSupportPlane: " + std::to_string(n) +
                " objects; a plane needs at least 3");
  }
  Eigen::Matrix3Xd anchors(3, n);
  for (int i = 0; i < n; ++i) {
    if (objects_mm[i].cols() == 0 || !objects_mm[i].allFinite()) {
      throw Error("FitSupportPlane: object " + std::to_string(i) +
                  " has no points or points that are not finite");
    }
    anchors.col(i) = objects_mm[i].rowwise().mean();
  }
  SupportPlane plane = LeastSquaresPlane(anchors);
  for (int iteration = 0; iteration < 3; ++iteration) {
    for (int i = 0; i < n; ++i) {
      Eigen::Index lowest = 0;
      (plane.normal.transpose() * objects_mm[i]).minCoeff(&lowest);
      anchors.col(i) = objects_mm[i].col(lowest);
    }
    plane = LeastSquaresPlane(anchors);
  }
  return plane;
}

Pose SupportPlanePose(const SupportPlane& plane) {
  const Eigen::Vector3d z = plane.normal.normalized();
  const Eigen::Vector3d reference = std::abs(z.x()) < 0.9
                                        ? Eigen::Vector3d::UnitX()
                                        : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = reference.cross(z).normalized();
  Eigen::Matrix3d rotation;
  rotation << x, z.cross(x), z;
  return Pose(rotation, plane.center_mm);
}

std::optional<Pose> BackWallPose(const SupportPlane& plane, double distance_mm,
                                 double side_mm) {
  // The camera's foot on the plane, offset_mm * normal, seen from the
  // plane's centre: the wall faces that way.
  const Eigen::Vector3d towards_camera =
      plane.offset_mm * plane.normal - plane.center_mm;
  if (towards_camera.norm() < std::sin(M_PI / 180.0) * plane.center_mm.norm()) {
    return std::nullopt;
  }
  const Eigen::Vector3d z = towards_camera.normalized();
  const Eigen::Vector3d y = plane.normal;
  Eigen::Matrix3d rotation;
  rotation << y.cross(z), y, z;
  return Pose(rotation,
              plane.center_mm - distance_mm * z + 0.5 * side_mm * plane.normal);
}

StandInRender RenderStandInDepth(Renderer& renderer, const Camera& camera,
                                 const std::vector<RenderObject>& objects,
                                 const KinectNoiseModel& kinect, Rng& rng) {
  const RenderOutput seen = renderer.Render(camera, objects);
  const cv::Mat& depth_mm = seen.depth_mm;
  std::vector<RenderObject> from_projector = objects;
  for (RenderObject& o : from_projector) {
    o.pose = kinect.ProjectorFromCamera() * o.pose;
  }
  const cv::Mat projector_depth_mm =
      renderer.Render(camera, from_projector).depth_mm;
  return {kinect.Apply(depth_mm,
                       kinect.ShadowMask(depth_mm, projector_depth_mm, camera),
                       camera, rng),
          seen.label};
}

}  // namespace posesynth

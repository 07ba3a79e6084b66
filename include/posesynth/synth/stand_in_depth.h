#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"
#include "posesynth/render/renderer.h"
#include "posesynth/synth/kinect_noise.h"

namespace posesynth {

// A stand-in depth image for a colour frame that has none (such as the LM-O
// RGB frames bundled for measurement), made from what its ground truth says:
// the annotated models at their poses, resting on a plane fitted under them,
// as the Kinect model measures them. It lets the forest and the energies run
// on the frame's real colours with an idealised geometry (the clutter is
// flat, nothing but the objects stands on the plane), so that what fails on
// such a frame fails through the colour, not the depth.

// The plane {x : normal . x = offset_mm} in the camera frame; normal is a
// unit vector pointing to the camera's side (normal . 0 > offset_mm).
struct SupportPlane {
  Eigen::Vector3d normal = Eigen::Vector3d(0, 0, -1);
  double offset_mm = 0.0;
  // A point of the plane under the objects (their lowest points' centroid,
  // projected onto it).
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();
};

// The plane on which objects rest, from their surface points in the camera
// frame (one 3xN matrix per object, at least 3 objects): the least-squares
// plane through the objects' centres gives a first normal n; then, three
// times, each object's lowest point along n (argmin n . x) is taken and n and
// the offset become those of the least-squares plane through these lowest
// points. Throws posesynth::Error for fewer than 3 objects, an object
// without points, or points that do not span a plane (collinear objects).
SupportPlane FitSupportPlane(const std::vector<Eigen::Matrix3Xd>& objects_mm);

// The pose that carries a mesh of the z = 0 plane (MakeTexturedPlane's)
// onto the support plane: its z axis onto the normal, its origin onto the
// plane's centre.
Pose SupportPlanePose(const SupportPlane& plane);

// The pose of a wall behind the objects for a square mesh of the z = 0 plane
// of side side_mm (MakeTexturedPlane's): perpendicular to the support plane,
// facing the camera, distance_mm behind the plane's centre as seen from the
// camera, its lower edge on the plane. Empty when the camera looks straight
// down on the plane (within 1 degree), where no wall behind is defined.
std::optional<Pose> BackWallPose(const SupportPlane& plane, double distance_mm,
                                 double side_mm);

// The stand-in of a frame: the objects (and the plane, one of them as the
// caller places it) rendered at the camera. depth_mm (CV_32FC1, mm, 0 = not
// measured) is that render measured by `kinect`, with the projector's
// shadows (KinectNoiseModel's Apply); label (CV_16UC1) the front-most
// object's label per pixel, 0 where none.
struct StandInRender {
  cv::Mat depth_mm;
  cv::Mat label;
};
StandInRender RenderStandInDepth(Renderer& renderer, const Camera& camera,
                                 const std::vector<RenderObject>& objects,
                                 const KinectNoiseModel& kinect, Rng& rng);

}  // namespace posesynth

#pragma once

#include <opencv2/core.hpp>

#include "posesynth/core/camera.h"
#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"

namespace posesynth {

// The settings of the Kinect v1 (structured light) depth model.
struct KinectNoiseConfig {
  // Axial noise of Nguyen et al. 2012 (3DIMPVT), Eq. 5, z in metres:
  //   sigma_z(z) = 1.2 mm + 1.9 mm (z - 0.4 m)^2 / m^2.
  double axial_sigma_mm = 1.2;
  double axial_quadratic_mm = 1.9;
  double axial_reference_m = 0.4;
  // Lateral noise (Nguyen et al. 2012: about 0.8 px) at depth edges:
  // pixels within one pixel of a jump larger than edge_jump_mm + edge_jump
  // _fraction z take the depth of a neighbour displaced by N(0, sigma^2).
  double lateral_sigma_px = 0.8;
  double edge_jump_mm = 10.0;
  double edge_jump_fraction = 0.02;
  // Disparity of a projector baseline_mm beside the camera (along +x),
  // quantised to 1 / disparity_subpixels px at the sensor's native focal
  // length (independent of the output image size).
  double baseline_mm = 75.0;
  double disparity_focal_px = 572.4114;
  double disparity_subpixels = 8.0;
  // A point is shadowed when the projector's first surface along its ray
  // is nearer than the point by more than this tolerance.
  double shadow_tolerance_mm = 3.0;
  double shadow_tolerance_fraction = 0.01;
  // Whether the projector lights the camera's whole view, as the Kinect's
  // does: LM-O's real depth holds 99.7% of the ape's pixels 7 px from the
  // left edge (docs/transfer.md). false, the model of earlier datasets,
  // gives the projector the camera's field of view shifted by the
  // baseline: no depth in a band fx baseline / z px wide at the left edge
  // (43 px at 1 m).
  bool projector_covers_view = false;
  // Grazing angles: depth goes missing with a probability rising linearly
  // from 0 at grazing_start_deg to 1 at grazing_end_deg (angle between the
  // surface normal and the viewing ray).
  double grazing_start_deg = 72.0;
  double grazing_end_deg = 85.0;
  double dropout_probability = 0.005;  // random missing pixels
  double min_range_mm = 300.0;
  double max_range_mm = 4000.0;
};

// A Kinect v1-like depth sensor: it turns an exact rendered depth image into
// what the sensor measures. Measured depth is missing (0) in the projector's
// shadow, at grazing angles, at random, and out of range; elsewhere
//   z_q = f b / (round(s f b / (z + n)) / s),  n ~ N(0, sigma_g^2),
// with f = disparity_focal_px, b = baseline_mm, s = disparity_subpixels:
// the disparity d = f b / z quantised to 1/s px. The quantisation adds about
// Delta(z)^2 / 12 to the variance, Delta(z) = z^2 / (s f b) the depth step,
// so that the total axial noise is Nguyen's sigma_z, which was measured on
// quantised Kinect depth:
//   sigma_g^2 = max(0, sigma_z(z)^2 - Delta(z)^2 / 12).
class KinectNoiseModel {
 public:
  explicit KinectNoiseModel(const KinectNoiseConfig& config);

  const KinectNoiseConfig& config() const { return config_; }
  double AxialSigmaMm(double depth_mm) const;     // Nguyen's sigma_z
  double DisparityStepMm(double depth_mm) const;  // Delta(z)
  double QuantizeMm(double depth_mm) const;

  // The projector's frame from the camera's: x_p = x_c - (baseline, 0, 0).
  // Rendering the scene with poses ProjectorFromCamera() * H (same
  // intrinsics) gives the projector's depth image.
  Pose ProjectorFromCamera() const;

  // CV_8UC1, 255 where the camera sees a surface (depth_mm > 0) that the
  // projector does not light: the projector depth at the point's projection
  // is nearer than the point (or the point projects outside its image).
  cv::Mat ShadowMask(const cv::Mat& depth_mm, const cv::Mat& projector_depth_mm,
                     const Camera& camera) const;

  // The measured depth (CV_32FC1, mm) for exact depth_mm and its shadow
  // mask. Throws posesynth::Error on images of the wrong type or size.
  cv::Mat Apply(const cv::Mat& depth_mm, const cv::Mat& shadow_mask,
                const Camera& camera, Rng& rng) const;

 private:
  KinectNoiseConfig config_;
};

}  // namespace posesynth

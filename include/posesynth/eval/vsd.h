#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "posesynth/core/camera.h"

namespace posesynth {

// The Visible Surface Discrepancy of a pose estimate (Hodan et al., ECCVW
// 2016; BOP 2019's variant, the BOP toolkit's pose_error.vsd with
// visib_mode "bop19"), from depth renders of the model at the estimate
// (depth_est) and at the truth (depth_gt) and the test image's depth, all in
// mm with 0 for no surface or no measurement. With D the distance images
// (D = depth * sqrt(((u - cx) / fx)^2 + ((v - cy) / fy)^2 + 1) at integer
// pixel coordinates u, v, as the toolkit's depth_im_to_dist_im_fast), the
// visibility masks are
//   V_gt  = D_gt > 0  and (D_gt - D_test <= delta  or  D_test = 0),
//   V_est = D_est > 0 and (D_est - D_test <= delta or  D_test = 0
//                          or p in V_gt),
// and for each tolerance tau (a fraction of the diameter)
//   e_tau = (|{p in V_gt & V_est : |D_gt - D_est| / d >= tau}|
//            + |V_gt | V_est| - |V_gt & V_est|) / |V_gt | V_est|,
// 1 when the union is empty. So the truth itself scores 0 wherever it is
// visible, and an estimate off by more than tau everywhere scores 1.
// BOP 2019's delta and taus: Bop19Thresholds (eval/bop19_score.h).
//
// One error per tau. Throws posesynth::Error when the images differ in size
// or type (CV_32FC1 each) or the diameter is not positive.
std::vector<double> VsdErrors(const cv::Mat& depth_est_mm,
                              const cv::Mat& depth_gt_mm,
                              const cv::Mat& depth_test_mm,
                              const Camera& camera, double diameter_mm,
                              double delta_mm, const std::vector<double>& taus);

}  // namespace posesynth

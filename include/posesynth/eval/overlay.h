#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace posesynth {

// Colours of the paper's qualitative figures (Krull et al. 2015, Fig. 1 and
// 6): the ground-truth silhouette in green, the estimate in blue (BGR).
inline const cv::Scalar kTruthSilhouetteBgr(0, 255, 0);
inline const cv::Scalar kEstimateSilhouetteBgr(255, 0, 0);

// A silhouette to outline: a CV_8UC1 mask (non-zero inside) and its colour.
struct Silhouette {
  cv::Mat mask;
  cv::Scalar color_bgr;
};

// A copy of a CV_8UC3 BGR image with the outline (every contour, holes
// included) of each silhouette drawn on it, thickness_px wide, in the given
// order. Throws posesynth::Error when the image is not CV_8UC3 or a mask is
// not CV_8UC1 of the image's size.
cv::Mat DrawSilhouettes(const cv::Mat& image_bgr,
                        const std::vector<Silhouette>& silhouettes,
                        int thickness_px = 2);

// The paper's overlay: the ground-truth silhouette in green, then the
// estimated one in blue on top. An empty mask is not drawn.
cv::Mat DrawPoseOverlay(const cv::Mat& image_bgr, const cv::Mat& truth_mask,
                        const cv::Mat& estimate_mask, int thickness_px = 2);

}  // namespace posesynth

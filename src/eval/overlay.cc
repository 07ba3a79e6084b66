#include "posesynth/eval/overlay.h"

#include <opencv2/imgproc.hpp>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

cv::Mat DrawSilhouettes(const cv::Mat& image_bgr,
                        const std::vector<Silhouette>& silhouettes,
                        int thickness_px) {
  if (image_bgr.empty() || image_bgr.type() != CV_8UC3) {
    throw Error(
        "DrawSilhouettes: the image must be a non-empty CV_8UC3 BGR "
        "image");
  }
  if (thickness_px < 1) {
    throw Error("DrawSilhouettes: thickness_px must be at least 1, got " +
                std::to_string(thickness_px));
  }
  cv::Mat canvas = image_bgr.clone();
  for (size_t i = 0; i < silhouettes.size(); ++i) {
    const cv::Mat& mask = silhouettes[i].mask;
    if (mask.type() != CV_8UC1 || mask.size() != image_bgr.size()) {
      throw Error("DrawSilhouettes: mask " + std::to_string(i) +
                  " must be CV_8UC1 of the image's size " +
                  std::to_string(image_bgr.cols) + "x" +
                  std::to_string(image_bgr.rows));
    }
    std::vector<std::vector<cv::Point>> contours;
    const cv::Mat inside = mask != 0;
    cv::findContours(inside, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
    cv::drawContours(canvas, contours, -1, silhouettes[i].color_bgr,
                     thickness_px, cv::LINE_8);
  }
  return canvas;
}

cv::Mat DrawPoseOverlay(const cv::Mat& image_bgr, const cv::Mat& truth_mask,
                        const cv::Mat& estimate_mask, int thickness_px) {
  std::vector<Silhouette> silhouettes;
  if (!truth_mask.empty()) {
    silhouettes.push_back({truth_mask, kTruthSilhouetteBgr});
  }
  if (!estimate_mask.empty()) {
    silhouettes.push_back({estimate_mask, kEstimateSilhouetteBgr});
  }
  return DrawSilhouettes(image_bgr, silhouettes, thickness_px);
}

}  // namespace posesynth

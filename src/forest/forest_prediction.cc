#include "posesynth/forest/forest_prediction.h"

#include <cmath>
#include <limits>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {

cv::Vec3f ObjectPrediction::CombinedCoordinateMm(int x, int y) const {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Vec3f combined(nan, nan, nan);
  const bool per_tree_probability =
      static_cast<int>(tree_probability.size()) == num_trees();
  float best_probability = -std::numeric_limits<float>::infinity();
  for (int t = 0; t < num_trees(); ++t) {
    const cv::Vec3f& c = tree_coordinates_mm[t].at<cv::Vec3f>(y, x);
    if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2])) {
      continue;
    }
    const float p_t = per_tree_probability ? tree_probability[t].at<float>(y, x)
                                           : probability.at<float>(y, x);
    if (p_t > best_probability) {
      best_probability = p_t;
      combined = c;
    }
  }
  return combined;
}

cv::Mat ObjectPrediction::CombinedCoordinatesMm() const {
  if (num_trees() == 0) return cv::Mat();
  cv::Mat combined(tree_coordinates_mm[0].size(), CV_32FC3);
  for (int y = 0; y < combined.rows; ++y) {
    cv::Vec3f* row = combined.ptr<cv::Vec3f>(y);
    for (int x = 0; x < combined.cols; ++x) row[x] = CombinedCoordinateMm(x, y);
  }
  return combined;
}

const ObjectPrediction& ForestPrediction::ForObject(int obj_id) const {
  for (const ObjectPrediction& object : objects) {
    if (object.obj_id == obj_id) return object;
  }
  throw Error("forest prediction: the forest was not trained for object " +
              std::to_string(obj_id));
}

size_t ForestPrediction::ImageBytes() const {
  auto bytes = [](const cv::Mat& image) {
    return image.total() * image.elemSize();
  };
  size_t total = 0;
  for (const ObjectPrediction& object : objects) {
    total += bytes(object.probability);
    for (const cv::Mat& image : object.tree_probability) total += bytes(image);
    for (const cv::Mat& image : object.tree_coordinates_mm) {
      total += bytes(image);
    }
  }
  return total;
}

}  // namespace posesynth

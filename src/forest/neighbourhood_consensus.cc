#include "posesynth/forest/neighbourhood_consensus.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

bool IsFinite(const cv::Vec3f& c) {
  return std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]);
}

// The robust mean of the window's coordinates around their per-axis median,
// for every likely pixel where some tree holds a mode.
void FilterCoordinates(const NeighbourhoodConsensus& consensus, int threads,
                       ObjectPrediction* object) {
  const int trees = object->num_trees();
  const cv::Mat& probability = object->probability;
  const int rows = probability.rows, cols = probability.cols;
  const int r = consensus.radius_px;
  const float inlier_sq = consensus.inlier_mm * consensus.inlier_mm;
  const std::vector<cv::Mat>& raw = object->tree_coordinates_mm;
  std::vector<cv::Mat> filtered(trees);
  for (int t = 0; t < trees; ++t) filtered[t] = raw[t].clone();
#pragma omp parallel num_threads(threads)
  {
    std::vector<cv::Vec3f> samples;
    std::vector<float> axis;
#pragma omp for schedule(dynamic, 8)
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x) {
        // A pixel unlikely the object keeps its coordinates: it would
        // otherwise take those of the object beside it.
        if (!(probability.ptr<float>(y)[x] >= consensus.min_probability)) {
          continue;
        }
        bool voted = false;
        for (int t = 0; t < trees && !voted; ++t) {
          voted = IsFinite(raw[t].at<cv::Vec3f>(y, x));
        }
        if (!voted) continue;
        samples.clear();
        for (int qy = std::max(0, y - r); qy <= std::min(rows - 1, y + r);
             ++qy) {
          const float* p = probability.ptr<float>(qy);
          for (int qx = std::max(0, x - r); qx <= std::min(cols - 1, x + r);
               ++qx) {
            if (!(p[qx] >= consensus.min_probability)) continue;
            for (int t = 0; t < trees; ++t) {
              const cv::Vec3f& c = raw[t].at<cv::Vec3f>(qy, qx);
              if (IsFinite(c)) samples.push_back(c);
            }
          }
        }
        // S holds the pixel's own coordinates, so it is never empty.
        cv::Vec3f median;
        for (int a = 0; a < 3; ++a) {
          axis.clear();
          for (const cv::Vec3f& s : samples) axis.push_back(s[a]);
          std::nth_element(axis.begin(), axis.begin() + axis.size() / 2,
                           axis.end());
          median[a] = axis[axis.size() / 2];
        }
        cv::Vec3f sum(0.0f, 0.0f, 0.0f);
        int inliers = 0;
        for (const cv::Vec3f& s : samples) {
          const cv::Vec3f d = s - median;
          if (d.dot(d) <= inlier_sq) {
            sum += s;
            ++inliers;
          }
        }
        if (inliers == 0) continue;
        const float n = static_cast<float>(inliers);
        const cv::Vec3f mean(sum[0] / n, sum[1] / n, sum[2] / n);
        for (int t = 0; t < trees; ++t) {
          cv::Vec3f& out = filtered[t].at<cv::Vec3f>(y, x);
          if (IsFinite(out)) out = mean;
        }
      }
    }
  }
  object->tree_coordinates_mm = std::move(filtered);
}

// image's mean over the pixels with depth of each window (0 without depth):
// box sums of image * depth over box counts of depth.
cv::Mat MeanOverDepth(const cv::Mat& image, const cv::Mat& depth_weight,
                      const cv::Mat& depth_count, int radius_px) {
  const cv::Size window(2 * radius_px + 1, 2 * radius_px + 1);
  cv::Mat sum;
  cv::boxFilter(image.mul(depth_weight), sum, CV_32F, window, cv::Point(-1, -1),
                false, cv::BORDER_CONSTANT);
  cv::Mat mean = cv::Mat::zeros(image.size(), CV_32FC1);
  for (int y = 0; y < image.rows; ++y) {
    const float* s = sum.ptr<float>(y);
    const float* w = depth_weight.ptr<float>(y);
    const float* n = depth_count.ptr<float>(y);
    float* out = mean.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (w[x] > 0.0f) out[x] = std::clamp(s[x] / n[x], 0.0f, 1.0f);
    }
  }
  return mean;
}

void CheckImage(const cv::Mat& image, int type, const cv::Size& size,
                const char* what) {
  if (image.type() != type || image.size() != size) {
    throw Error(std::string("neighbourhood consensus: ") + what +
                " is not of the depth image's size and type");
  }
}

}  // namespace

void NeighbourhoodConsensus::Validate() const {
  if (radius_px < 0 || radius_px > 15) {
    throw Error("neighbourhood consensus: radius_px must lie in [0, 15], not " +
                std::to_string(radius_px));
  }
  if (!std::isfinite(inlier_mm) || !(inlier_mm > 0.0f)) {
    throw Error("neighbourhood consensus: inlier_mm must be positive, not " +
                std::to_string(inlier_mm));
  }
  if (!(min_probability >= 0.0f && min_probability < 1.0f)) {
    throw Error(
        "neighbourhood consensus: min_probability must lie in [0, 1), not " +
        std::to_string(min_probability));
  }
}

std::string NeighbourhoodConsensus::ToString() const {
  std::ostringstream out;
  out << "consensus_radius_px=" << radius_px
      << " consensus_inlier_mm=" << inlier_mm
      << " consensus_min_probability=" << min_probability
      << " consensus_smooth_probability=" << smooth_probability;
  return out.str();
}

void ApplyNeighbourhoodConsensus(const NeighbourhoodConsensus& consensus,
                                 const cv::Mat& depth_mm, int num_threads,
                                 ForestPrediction* prediction) {
  consensus.Validate();
  if (!consensus.enabled()) return;
  if (depth_mm.type() != CV_32FC1) {
    throw Error("neighbourhood consensus: the depth image must be CV_32FC1");
  }
  const cv::Size size = depth_mm.size();
  for (const ObjectPrediction& object : prediction->objects) {
    CheckImage(object.probability, CV_32FC1, size, "a probability image");
    for (const cv::Mat& p : object.tree_probability) {
      CheckImage(p, CV_32FC1, size, "a tree's probability image");
    }
    for (const cv::Mat& c : object.tree_coordinates_mm) {
      CheckImage(c, CV_32FC3, size, "a tree's coordinate image");
    }
  }
  const int threads = num_threads > 0 ? num_threads : omp_get_max_threads();
  cv::Mat depth_weight, depth_count;
  if (consensus.smooth_probability) {
    depth_weight.create(size, CV_32FC1);
    for (int y = 0; y < size.height; ++y) {
      const float* d = depth_mm.ptr<float>(y);
      float* w = depth_weight.ptr<float>(y);
      for (int x = 0; x < size.width; ++x) {
        w[x] = std::isfinite(d[x]) && d[x] > 0.0f ? 1.0f : 0.0f;
      }
    }
    const int side = 2 * consensus.radius_px + 1;
    cv::boxFilter(depth_weight, depth_count, CV_32F, cv::Size(side, side),
                  cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  }
  for (ObjectPrediction& object : prediction->objects) {
    if (consensus.smooth_probability) {
      object.probability = MeanOverDepth(object.probability, depth_weight,
                                         depth_count, consensus.radius_px);
      for (cv::Mat& p : object.tree_probability) {
        p = MeanOverDepth(p, depth_weight, depth_count, consensus.radius_px);
      }
    }
    if (object.num_trees() > 0) FilterCoordinates(consensus, threads, &object);
  }
}

}  // namespace posesynth

#include "posesynth/synth/kinect_noise.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

void CheckDepth(const cv::Mat& depth_mm, const Camera& camera,
                const char* what) {
  if (depth_mm.type() != CV_32FC1 || depth_mm.cols != camera.width() ||
      depth_mm.rows != camera.height()) {
    throw Error(std::string("KinectNoiseModel: ") + what +
                " must be CV_32FC1 of the camera's size " +
                std::to_string(camera.width()) + "x" +
                std::to_string(camera.height()));
  }
}

}  // namespace

KinectNoiseModel::KinectNoiseModel(const KinectNoiseConfig& config)
    : config_(config) {
  if (config.baseline_mm <= 0 || config.disparity_focal_px <= 0 ||
      config.disparity_subpixels <= 0) {
    throw Error(
        "KinectNoiseConfig: baseline_mm, disparity_focal_px and "
        "disparity_subpixels must be positive");
  }
  if (config.grazing_end_deg <= config.grazing_start_deg) {
    throw Error(
        "KinectNoiseConfig: grazing_end_deg must exceed grazing_start_deg");
  }
}

double KinectNoiseModel::AxialSigmaMm(double depth_mm) const {
  const double dz_m = depth_mm / 1000.0 - config_.axial_reference_m;
  return config_.axial_sigma_mm + config_.axial_quadratic_mm * dz_m * dz_m;
}

double KinectNoiseModel::DisparityStepMm(double depth_mm) const {
  return depth_mm * depth_mm /
         (config_.disparity_subpixels * config_.disparity_focal_px *
          config_.baseline_mm);
}

double KinectNoiseModel::QuantizeMm(double depth_mm) const {
  if (depth_mm <= 0) return 0.0;
  const double fb = config_.disparity_focal_px * config_.baseline_mm;
  const double s = config_.disparity_subpixels;
  const double disparity = std::round(s * fb / depth_mm) / s;
  return disparity > 0 ? fb / disparity : 0.0;
}

Pose KinectNoiseModel::ProjectorFromCamera() const {
  return Pose(Eigen::Matrix3d::Identity(),
              Eigen::Vector3d(-config_.baseline_mm, 0.0, 0.0));
}

cv::Mat KinectNoiseModel::ShadowMask(const cv::Mat& depth_mm,
                                     const cv::Mat& projector_depth_mm,
                                     const Camera& camera) const {
  CheckDepth(depth_mm, camera, "depth");
  CheckDepth(projector_depth_mm, camera, "projector depth");
  cv::Mat shadow(depth_mm.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* z_row = depth_mm.ptr<float>(y);
    uint8_t* out = shadow.ptr<uint8_t>(y);
    for (int x = 0; x < depth_mm.cols; ++x) {
      const double z = z_row[x];
      if (!(z > 0)) continue;
      // The point in the projector's frame: shifted by the baseline along x,
      // same z; its projector pixel u_p = u - fx b / z.
      const double u = x - camera.fx() * config_.baseline_mm / z;
      const int iu = static_cast<int>(std::lround(u));
      if (iu < 0 || iu >= depth_mm.cols) {
        // Beyond the rendered projector view: lit, or outside a projector
        // of the camera's field of view.
        if (!config_.projector_covers_view) out[x] = 255;
        continue;
      }
      const double zp = projector_depth_mm.at<float>(y, iu);
      const double tolerance =
          config_.shadow_tolerance_mm + config_.shadow_tolerance_fraction * z;
      if (zp > 0 && zp < z - tolerance) out[x] = 255;
    }
  }
  return shadow;
}

cv::Mat KinectNoiseModel::Apply(const cv::Mat& depth_mm,
                                const cv::Mat& shadow_mask,
                                const Camera& camera, Rng& rng) const {
  CheckDepth(depth_mm, camera, "depth");
  if (shadow_mask.type() != CV_8UC1 || shadow_mask.size() != depth_mm.size()) {
    throw Error(
        "KinectNoiseModel: shadow mask must be CV_8UC1 of the depth's size");
  }
  const int w = depth_mm.cols, h = depth_mm.rows;
  std::mt19937_64& engine = rng.engine();
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto z_at = [&](int x, int y) { return depth_mm.at<float>(y, x); };

  // 1. Pixels the sensor cannot measure: shadow, grazing angle, range.
  const double cos_start = std::cos(config_.grazing_start_deg * M_PI / 180.0);
  const double cos_end = std::cos(config_.grazing_end_deg * M_PI / 180.0);
  cv::Mat measurable(h, w, CV_8UC1, cv::Scalar(0));
  cv::Mat edge(h, w, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double z = z_at(x, y);
      if (!(z > 0)) continue;
      const double jump = config_.edge_jump_mm + config_.edge_jump_fraction * z;
      // Depth edges: a neighbour much nearer, farther or empty.
      bool is_edge = false;
      for (int dy = -1; dy <= 1 && !is_edge; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          if (std::abs(z_at(nx, ny) - z) > jump) {
            is_edge = true;
            break;
          }
        }
      }
      edge.at<uint8_t>(y, x) = is_edge ? 255 : 0;
      if (shadow_mask.at<uint8_t>(y, x)) continue;
      // Normal from the back-projected neighbours (central differences,
      // one-sided where a neighbour lies across a jump of more than a
      // quarter of the depth: steep surfaces, up to 85 degrees at 1 px of
      // 2 mm, keep their neighbours; silhouettes get a one-sided normal).
      const Eigen::Vector3d p = camera.BackProject(Eigen::Vector2d(x, y), z);
      auto neighbour = [&](int nx, int ny, Eigen::Vector3d* q) {
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) return false;
        const double zn = z_at(nx, ny);
        if (!(zn > 0) || std::abs(zn - z) > 0.25 * z) return false;
        *q = camera.BackProject(Eigen::Vector2d(nx, ny), zn);
        return true;
      };
      Eigen::Vector3d a, b, tx, ty;
      const bool right = neighbour(x + 1, y, &a),
                 left = neighbour(x - 1, y, &b);
      if (right && left) {
        tx = a - b;
      } else if (right) {
        tx = a - p;
      } else if (left) {
        tx = p - b;
      } else {
        tx = Eigen::Vector3d::Zero();
      }
      const bool down = neighbour(x, y + 1, &a), up = neighbour(x, y - 1, &b);
      if (down && up) {
        ty = a - b;
      } else if (down) {
        ty = a - p;
      } else if (up) {
        ty = p - b;
      } else {
        ty = Eigen::Vector3d::Zero();
      }
      const Eigen::Vector3d n = tx.cross(ty);
      if (n.norm() > 0) {
        const double cos_angle = std::abs(n.dot(p)) / (n.norm() * p.norm());
        if (cos_angle < cos_start) {
          const double missing =
              std::min(1.0, (cos_start - cos_angle) / (cos_start - cos_end));
          if (uniform(engine) < missing) continue;
        }
      }
      measurable.at<uint8_t>(y, x) = 255;
    }
  }

  // 2. Lateral noise at edges, axial noise, disparity quantisation,
  //    dropout, range.
  cv::Mat out(h, w, CV_32FC1, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      int sx = x, sy = y;
      if (edge.at<uint8_t>(y, x)) {
        sx = std::clamp(x + static_cast<int>(std::lround(
                                config_.lateral_sigma_px * normal(engine))),
                        0, w - 1);
        sy = std::clamp(y + static_cast<int>(std::lround(
                                config_.lateral_sigma_px * normal(engine))),
                        0, h - 1);
      }
      if (!measurable.at<uint8_t>(sy, sx)) continue;
      const double z = z_at(sx, sy);
      const double sigma = AxialSigmaMm(z);
      const double step = DisparityStepMm(z);
      const double sigma_g =
          std::sqrt(std::max(0.0, sigma * sigma - step * step / 12.0));
      const double measured = QuantizeMm(z + sigma_g * normal(engine));
      if (uniform(engine) < config_.dropout_probability) continue;
      if (measured < config_.min_range_mm || measured > config_.max_range_mm) {
        continue;
      }
      out.at<float>(y, x) = static_cast<float>(measured);
    }
  }
  return out;
}

}  // namespace posesynth

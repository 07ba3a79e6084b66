#include "posesynth/energy/brachmann_energy.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "posesynth/core/error.h"
#include "posesynth/energy/window.h"

namespace posesynth {
namespace {

const BrachmannEnergyConfig& Checked(const BrachmannEnergyConfig& config) {
  if (!(config.depth_weight >= 0) || !(config.coordinate_weight >= 0) ||
      !(config.probability_weight >= 0) || !(config.depth_threshold_mm > 0) ||
      !(config.coordinate_threshold_mm > 0) || !(config.min_probability > 0) ||
      !(config.min_probability < 1) || config.window_px < 1 ||
      config.max_triangles < 1) {
    throw Error(
        "BrachmannEnergy: weights must be >= 0, thresholds > 0, "
        "min_probability in (0, 1), window_px and max_triangles >= 1");
  }
  return config;
}

}  // namespace

BrachmannEnergy::BrachmannEnergy(const BrachmannEnergyConfig& config)
    : config_(config),
      renderer_(Checked(config).window_px, config.max_triangles) {}

double BrachmannEnergy::max_energy() const {
  return config_.depth_weight + config_.coordinate_weight +
         config_.probability_weight;
}

BrachmannResiduals BrachmannEnergy::ComputeResiduals(
    const Observation& observation, const Pose& pose) {
  if (!observation.camera || !observation.depth_mm || !observation.prediction ||
      !observation.model) {
    throw Error(
        "BrachmannEnergy: the observation lacks camera, depth, "
        "prediction or model");
  }
  const Camera& camera = *observation.camera;
  const ObjectPrediction& prediction = *observation.prediction;
  const cv::Mat& depth = *observation.depth_mm;
  const cv::Size size(camera.width(), camera.height());
  if (depth.size() != size || depth.type() != CV_32FC1 ||
      prediction.probability.size() != size || prediction.num_trees() == 0) {
    throw Error("BrachmannEnergy: depth or prediction of object " +
                std::to_string(prediction.obj_id) +
                " does not match the camera's image size");
  }
  BrachmannResiduals residuals;
  residuals.num_trees = prediction.num_trees();
  ++cost_.evaluations;
  const RenderWindow window = ObjectWindow(
      camera, pose, observation.model->info.diameter_mm, config_.window_px);
  if (window.output_width <= 0) return residuals;
  const RenderOutput render =
      renderer_.Render(camera, *observation.model, pose, window);
  ++cost_.renders;

  const bool per_tree_probability =
      static_cast<int>(prediction.tree_probability.size()) ==
      residuals.num_trees;
  for (int row = 0; row < window.output_height; ++row) {
    const uint16_t* label = render.label.ptr<uint16_t>(row);
    const float* rendered_depth = render.depth_mm.ptr<float>(row);
    const cv::Vec3f* rendered_coordinates =
        render.object_coordinates_mm.ptr<cv::Vec3f>(row);
    for (int col = 0; col < window.output_width; ++col) {
      if (label[col] == 0) continue;
      ++residuals.mask_px;
      const cv::Point pixel = WindowSamplePixel(window, col, row);
      if (pixel.x < 0 || pixel.y < 0 || pixel.x >= size.width ||
          pixel.y >= size.height) {
        ++residuals.outside_px;
        continue;
      }
      const float observed_depth = depth.at<float>(pixel);
      if (observed_depth > 0 && std::isfinite(observed_depth)) {
        residuals.depth_error_mm.push_back(
            std::abs(observed_depth - rendered_depth[col]));
      }
      const cv::Vec3f& y_h = rendered_coordinates[col];
      for (int tree = 0; tree < residuals.num_trees; ++tree) {
        const cv::Vec3f y =
            prediction.tree_coordinates_mm[tree].at<cv::Vec3f>(pixel);
        residuals.coordinate_error_mm.push_back(
            std::isfinite(y[0]) ? static_cast<float>(cv::norm(y - y_h))
                                : std::numeric_limits<float>::infinity());
        residuals.probability.push_back(
            per_tree_probability
                ? prediction.tree_probability[tree].at<float>(pixel)
                : prediction.probability.at<float>(pixel));
      }
    }
  }
  return residuals;
}

void BrachmannEnergy::Terms(const BrachmannResiduals& residuals,
                            const BrachmannEnergyConfig& config,
                            double* depth_term, double* coordinate_term,
                            double* probability_term) {
  if (residuals.mask_px == 0) {
    *depth_term = *coordinate_term = *probability_term = 1.0;
    return;
  }
  // Mask pixels outside the image cost 1 in every term.
  const double outside = residuals.outside_px;
  double depth_sum = 0.0;
  for (float error : residuals.depth_error_mm) {
    depth_sum += std::min<double>(error, config.depth_threshold_mm);
  }
  depth_sum /= config.depth_threshold_mm;

  const double tau_y_sq =
      config.coordinate_threshold_mm * config.coordinate_threshold_mm;
  double coordinate_sum = 0.0;
  for (float error : residuals.coordinate_error_mm) {
    coordinate_sum += std::min<double>(double(error) * error, tau_y_sq);
  }
  const double tau_o = -std::log(config.min_probability);
  double probability_sum = 0.0;
  for (float p : residuals.probability) {
    probability_sum += p > 0 ? std::min(-std::log(double(p)), tau_o) : tau_o;
  }
  const double trees = std::max(residuals.num_trees, 1);
  const double mask = residuals.mask_px;
  *depth_term = (outside + depth_sum) / mask;
  *coordinate_term = (outside + coordinate_sum / tau_y_sq / trees) / mask;
  *probability_term = (outside + probability_sum / tau_o / trees) / mask;
}

double BrachmannEnergy::Combine(const BrachmannResiduals& residuals,
                                const BrachmannEnergyConfig& config) {
  double depth_term, coordinate_term, probability_term;
  Terms(residuals, config, &depth_term, &coordinate_term, &probability_term);
  return config.depth_weight * depth_term +
         config.coordinate_weight * coordinate_term +
         config.probability_weight * probability_term;
}

double BrachmannEnergy::Evaluate(const Observation& observation,
                                 const Pose& pose) {
  return Combine(ComputeResiduals(observation, pose), config_);
}

}  // namespace posesynth

#include "posesynth/synth/color_noise.h"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {

namespace {

// A direction uniform on the spherical cap of half-angle max_angle about the
// axis towards the camera (-z in camera coordinates).
Eigen::Vector3d RandomLightDirection(double max_angle_deg, Rng& rng) {
  const double cos_max = std::cos(max_angle_deg * M_PI / 180.0);
  const double cos_theta = rng.Uniform(cos_max, 1.0);
  const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
  const double phi = rng.Uniform(0.0, 2.0 * M_PI);
  return Eigen::Vector3d(sin_theta * std::cos(phi), sin_theta * std::sin(phi),
                         -cos_theta);
}

// (1 + w, 1, 1 - w) for R, G, B with w ~ U(-spread, spread); mean 1.
Eigen::Vector3d RandomLightColor(double spread, Rng& rng) {
  if (spread == 0.0) return Eigen::Vector3d::Ones();
  const double w = rng.Uniform(-spread, spread);
  return Eigen::Vector3d(1.0 + w, 1.0, 1.0 - w);
}

}  // namespace

void ValidateLights(const ColorNoiseConfig& config) {
  if (config.max_lights < 1 || config.max_lights > ShadingOptions::kMaxLights ||
      !(config.light_color_spread >= 0.0 && config.light_color_spread < 1.0)) {
    throw Error("ColorNoiseConfig: max_lights must lie in [1, " +
                std::to_string(ShadingOptions::kMaxLights) +
                "] and light_color_spread in [0, 1)");
  }
}

ShadingOptions RandomShading(const ColorNoiseConfig& config, Rng& rng) {
  ValidateLights(config);
  // The key light's draws come first, in the order of the one-light model.
  const Eigen::Vector3d key =
      RandomLightDirection(config.max_light_angle_deg, rng);
  ShadingOptions shading;
  shading.ambient_rgb = Eigen::Vector3d::Constant(
      rng.Uniform(config.min_ambient, config.max_ambient));
  const double diffuse = rng.Uniform(config.min_diffuse, config.max_diffuse);
  const int num_lights =
      config.max_lights == 1 ? 1 : rng.UniformInt(1, config.max_lights);
  std::vector<double> weights = {1.0};
  shading.lights = {DirectionalLight{key, Eigen::Vector3d::Ones()}};
  for (int k = 1; k < num_lights; ++k) {
    shading.lights.push_back(
        {RandomLightDirection(config.max_light_angle_deg, rng),
         Eigen::Vector3d::Ones()});
    weights.push_back(rng.Uniform(0.0, 1.0));
  }
  double total_weight = 0.0;
  for (double w : weights) total_weight += w;
  for (int k = 0; k < num_lights; ++k) {
    shading.lights[k].rgb = diffuse * weights[k] / total_weight *
                            RandomLightColor(config.light_color_spread, rng);
  }
  return shading;
}

cv::Mat ApplyColorNoise(const cv::Mat& bgr, const ColorNoiseConfig& config,
                        Rng& rng) {
  if (bgr.type() != CV_8UC3) {
    throw Error("ApplyColorNoise: the image must be CV_8UC3");
  }
  const double brightness = 1.0 + rng.Gaussian(0.0, config.brightness_sigma);
  cv::Scalar gain;
  for (int c = 0; c < 3; ++c) {
    gain[c] = brightness * (1.0 + rng.Gaussian(0.0, config.gain_sigma));
  }
  cv::Mat image;
  bgr.convertTo(image, CV_32FC3);
  cv::multiply(image, gain, image);
  // Drawn only when asked, so that other configs keep their random stream.
  if (config.min_saturation_scale < 1.0) {
    const double saturation = rng.Uniform(config.min_saturation_scale, 1.0);
    cv::Mat grey;
    cv::transform(image, grey, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
    cv::Mat grey3;
    cv::merge(std::vector<cv::Mat>{grey, grey, grey}, grey3);
    cv::addWeighted(image, saturation, grey3, 1.0 - saturation, 0.0, image);
  }
  const double blur_sigma = rng.Uniform(0.0, config.max_blur_sigma_px);
  if (blur_sigma > 0.05) {
    cv::GaussianBlur(image, image, cv::Size(0, 0), blur_sigma);
  }
  if (config.noise_sigma > 0) {
    std::normal_distribution<float> normal(
        0.0f, static_cast<float>(config.noise_sigma));
    std::mt19937_64& engine = rng.engine();
    for (int y = 0; y < image.rows; ++y) {
      float* row = image.ptr<float>(y);
      for (int i = 0; i < image.cols * 3; ++i) row[i] += normal(engine);
    }
  }
  cv::Mat out;
  image.convertTo(out, CV_8UC3);  // rounds and saturates to 0..255
  return out;
}

}  // namespace posesynth

#include "posesynth/synth/color_noise.h"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {

ShadingOptions RandomShading(const ColorNoiseConfig& config, Rng& rng) {
  // A direction uniform on the spherical cap of half-angle max_light_angle
  // about the axis towards the camera (-z in camera coordinates).
  const double cos_max = std::cos(config.max_light_angle_deg * M_PI / 180.0);
  const double cos_theta = rng.Uniform(cos_max, 1.0);
  const double sin_theta = std::sqrt(1.0 - cos_theta * cos_theta);
  const double phi = rng.Uniform(0.0, 2.0 * M_PI);
  ShadingOptions shading;
  shading.light_direction_camera = Eigen::Vector3d(
      sin_theta * std::cos(phi), sin_theta * std::sin(phi), -cos_theta);
  shading.ambient = rng.Uniform(config.min_ambient, config.max_ambient);
  shading.diffuse = rng.Uniform(config.min_diffuse, config.max_diffuse);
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

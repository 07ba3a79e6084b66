#pragma once

#include <opencv2/core.hpp>

#include "posesynth/core/rng.h"
#include "posesynth/render/renderer.h"

namespace posesynth {

// Random lighting and an RGB sensor's imperfections.
struct ColorNoiseConfig {
  double min_ambient = 0.25, max_ambient = 0.55;
  // The diffuse strength of all lights together.
  double min_diffuse = 0.4, max_diffuse = 0.8;
  // Lights come from within this angle of the camera's viewing axis.
  double max_light_angle_deg = 70.0;
  // Lights per image, U{1, ..., max_lights} (at most
  // ShadingOptions::kMaxLights): a key light of weight 1 and fill lights of
  // weight U(0, 1) share the diffuse strength in proportion to their weights.
  int max_lights = 1;
  // Each light's colour runs from cool to warm: R, G, B strengths in the
  // ratio (1 + w, 1, 1 - w), w ~ U(-light_color_spread, light_color_spread),
  // scaled to the light's strength on average; 0 gives white lights.
  double light_color_spread = 0.0;
  double gain_sigma = 0.06;        // per channel, multiplicative
  double brightness_sigma = 0.08;  // all channels, multiplicative
  double max_blur_sigma_px = 0.8;  // Gaussian blur, sigma ~ U(0, max)
  double noise_sigma = 3.0;        // additive Gaussian, in 0..255 units
  // Saturation scale s ~ U(min, 1): c' = g + s (c - g), g the pixel's grey
  // (channel mean); a camera of washed-out colour such as the Kinect's.
  double min_saturation_scale = 1.0;
};

// Throws posesynth::Error unless 1 <= max_lights <= ShadingOptions::kMaxLights
// and 0 <= light_color_spread < 1.
void ValidateLights(const ColorNoiseConfig& config);

// Lambert + ambient shading with random lights (the renderer's model). With
// one white light (the defaults) it draws the same numbers as it always has,
// so the generator's earlier datasets stay what their seeds made.
ShadingOptions RandomShading(const ColorNoiseConfig& config, Rng& rng);

// A camera's image of the rendered colours bgr (CV_8UC3): colour jitter
// c' = brightness * gain_c * c, the saturation scale, a slight Gaussian blur,
// additive Gaussian noise, rounded and clamped to 0..255.
cv::Mat ApplyColorNoise(const cv::Mat& bgr, const ColorNoiseConfig& config,
                        Rng& rng);

}  // namespace posesynth

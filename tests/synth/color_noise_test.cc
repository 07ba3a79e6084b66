#include "posesynth/synth/color_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

double AngleFromCameraAxisDeg(const Eigen::Vector3d& towards_light) {
  return std::acos(-towards_light.normalized().z()) * 180.0 / M_PI;
}

TEST(RandomShading, OneWhiteLightDrawsTheOneLightModelsNumbers) {
  const ColorNoiseConfig config;  // one white light
  Rng rng(7), reference(7);
  const ShadingOptions shading = RandomShading(config, rng);
  // The one-light model's draws: cos(theta), phi, ambient, diffuse.
  const double cos_max = std::cos(config.max_light_angle_deg * M_PI / 180.0);
  const double cos_theta = reference.Uniform(cos_max, 1.0);
  reference.Uniform(0.0, 2.0 * M_PI);
  const double ambient =
      reference.Uniform(config.min_ambient, config.max_ambient);
  const double diffuse =
      reference.Uniform(config.min_diffuse, config.max_diffuse);
  ASSERT_EQ(shading.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(shading.lights[0].direction_camera.z(), -cos_theta);
  EXPECT_DOUBLE_EQ(shading.lights[0].direction_camera.norm(), 1.0);
  EXPECT_EQ(shading.ambient_rgb, Eigen::Vector3d::Constant(ambient));
  EXPECT_EQ(shading.lights[0].rgb, Eigen::Vector3d::Constant(diffuse));
  // Nothing more was drawn: both streams go on alike.
  EXPECT_EQ(rng.Uniform(), reference.Uniform());
}

TEST(RandomShading, SeveralColouredLightsShareTheDiffuseStrength) {
  ColorNoiseConfig config;
  config.max_lights = 3;
  config.light_color_spread = 0.2;
  Rng rng(11);
  std::set<size_t> counts;
  bool warm = false, cool = false;
  for (int i = 0; i < 300; ++i) {
    const ShadingOptions shading = RandomShading(config, rng);
    ASSERT_GE(shading.lights.size(), 1u);
    ASSERT_LE(shading.lights.size(), 3u);
    counts.insert(shading.lights.size());
    EXPECT_GE(shading.ambient_rgb.x(), config.min_ambient);
    EXPECT_LE(shading.ambient_rgb.x(), config.max_ambient);
    // Each colour (1 + w, 1, 1 - w) has mean 1, so the lights' mean
    // strengths add up to the drawn diffuse strength.
    double diffuse = 0.0;
    for (const DirectionalLight& light : shading.lights) {
      diffuse += light.rgb.mean();
      const double w = light.rgb.x() / light.rgb.y() - 1.0;
      EXPECT_NEAR(1.0 - light.rgb.z() / light.rgb.y(), w, 1e-12);
      EXPECT_LE(std::abs(w), 0.2 + 1e-12);
      warm |= w > 0.1;
      cool |= w < -0.1;
      EXPECT_LE(AngleFromCameraAxisDeg(light.direction_camera),
                config.max_light_angle_deg + 1e-9);
      // The key light has weight 1, the fill lights at most 1.
      EXPECT_LE(light.rgb.mean(), shading.lights[0].rgb.mean() + 1e-12);
    }
    EXPECT_GE(diffuse, config.min_diffuse - 1e-12);
    EXPECT_LE(diffuse, config.max_diffuse + 1e-12);
  }
  EXPECT_EQ(counts, (std::set<size_t>{1, 2, 3}));
  EXPECT_TRUE(warm);
  EXPECT_TRUE(cool);
}

TEST(RandomShading, RefusesLightCountsAndSpreadsOutOfRange) {
  const std::string expected =
      "ColorNoiseConfig: max_lights must lie in [1, 4] and "
      "light_color_spread in [0, 1)";
  for (const auto& [lights, spread] :
       {std::pair{0, 0.0}, std::pair{5, 0.0}, std::pair{2, -0.1},
        std::pair{2, 1.0}, std::pair{2, std::nan("")}}) {
    ColorNoiseConfig config;
    config.max_lights = lights;
    config.light_color_spread = spread;
    Rng rng(1);
    try {
      RandomShading(config, rng);
      ADD_FAILURE() << lights << " lights, spread " << spread << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), expected);
    }
  }
}

}  // namespace
}  // namespace posesynth

#include "posesynth/energy/oracle_energy.h"

#include <gtest/gtest.h>

#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"

namespace posesynth {
namespace {

// A 100 x 60 x 20 mm box of 8 vertices (no symmetries in its info: ADD).
ObjectModel Box() {
  ObjectModel model;
  model.obj_id = 3;
  for (int i = 0; i < 8; ++i) {
    model.mesh.vertices_mm.emplace_back((i & 1) ? 50.0f : -50.0f,
                                        (i & 2) ? 30.0f : -30.0f,
                                        (i & 4) ? 10.0f : -10.0f);
  }
  model.info.diameter_mm = 2.0 * std::sqrt(50.0 * 50 + 30 * 30 + 10 * 10);
  return model;
}

TEST(OracleEnergyTest, IsTheCriterionErrorInDiameters) {
  const PoseErrors errors(Box());
  const Pose truth(SO3Exp(Eigen::Vector3d(0.3, -0.2, 0.1)),
                   Eigen::Vector3d(10, -20, 700));
  OracleEnergy energy;
  const Observation unused;
  EXPECT_THROW(energy.Evaluate(unused, truth), Error);
  energy.SetTruth(&errors, truth);
  EXPECT_NEAR(energy.Evaluate(unused, truth), 0.0, 1e-12);
  // A translation by d moves every vertex by d: ADD = d.
  const double d = 0.08 * errors.diameter_mm();
  const Pose shifted(truth.rotation(),
                     truth.translation_mm() + Eigen::Vector3d(0, 0, d));
  EXPECT_NEAR(energy.Evaluate(unused, shifted), 0.08, 1e-9);
  EXPECT_TRUE(errors.IsCorrect(shifted, truth));
  const Pose farther(truth.rotation(),
                     truth.translation_mm() + Eigen::Vector3d(0, 0, 2 * d));
  EXPECT_NEAR(energy.Evaluate(unused, farther), 0.16, 1e-9);
  EXPECT_FALSE(errors.IsCorrect(farther, truth));
  EXPECT_EQ(energy.cost().evaluations, 3);  // the refused one uncounted
}

}  // namespace
}  // namespace posesynth

#include "posesynth/energy/brachmann_energy.h"

#include <gtest/gtest.h>

#include <vector>

#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"
#include "posesynth/energy/energy_factory.h"
#include "synthetic_frame_testing.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

// The truth moved by a rotation of angle_rad about a random axis through the
// object's centre and a translation of translation_mm in a random direction.
Pose Perturb(const Pose& truth, double angle_rad, double translation_mm,
             Rng& rng) {
  const Eigen::Vector3d axis =
      Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian())
          .normalized();
  const Eigen::Vector3d direction =
      Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian())
          .normalized();
  return Pose(SO3Exp(angle_rad * axis) * truth.rotation(),
              truth.translation_mm() + translation_mm * direction);
}

SyntheticFrame OccludedFrame() {
  SyntheticFrameOptions options;
  options.obj_id = 6;           // cat
  options.occluder_obj_id = 1;  // ape, in front
  options.occluder_offset_mm = Eigen::Vector3d(55, 20, -120);
  options.outlier_fraction = 0.3;
  return MakeSyntheticFrame(options);
}

TEST(BrachmannEnergyTest, LowestAtTruthAndGrowingWithThePerturbation) {
  const SyntheticFrame frame = OccludedFrame();
  ASSERT_GT(frame.visible_fraction(), 0.5);
  ASSERT_LT(frame.visible_fraction(), 0.95);
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  const Observation observation = frame.observation();
  const double truth_energy = energy.Evaluate(observation, frame.truth);

  Rng rng(7);
  const std::vector<double> angles_deg = {2, 5, 10, 20};
  const std::vector<double> translations_mm = {4, 10, 20, 40};
  const int per_level = 12;
  std::vector<double> mean_energy;
  for (size_t level = 0; level < angles_deg.size(); ++level) {
    double sum = 0.0;
    for (int k = 0; k < per_level; ++k) {
      const Pose pose = Perturb(frame.truth, angles_deg[level] * M_PI / 180.0,
                                translations_mm[level], rng);
      const double e = energy.Evaluate(observation, pose);
      EXPECT_GT(e, truth_energy) << "level " << level << " sample " << k;
      sum += e;
    }
    mean_energy.push_back(sum / per_level);
  }
  for (size_t level = 1; level < mean_energy.size(); ++level) {
    EXPECT_GT(mean_energy[level], mean_energy[level - 1]) << "level " << level;
  }
  EXPECT_EQ(energy.cost().evaluations, 1 + 4 * per_level);
  EXPECT_EQ(energy.cost().renders, 1 + 4 * per_level);
}

TEST(BrachmannEnergyTest, TermsAreSmallAtTheTruthOfExactPredictions) {
  SyntheticFrameOptions options;
  options.obj_id = 6;
  const SyntheticFrame frame = MakeSyntheticFrame(options);
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  const BrachmannResiduals residuals =
      energy.ComputeResiduals(frame.observation(), frame.truth);
  EXPECT_GT(residuals.mask_px, 500);
  EXPECT_EQ(residuals.outside_px, 0);
  double depth_term, coordinate_term, probability_term;
  BrachmannEnergy::Terms(residuals, energy.config(), &depth_term,
                         &coordinate_term, &probability_term);
  // Depth noise 1.5 mm against tau 50 mm; coordinates off only where the
  // decimated mesh's silhouette differs from the full one's.
  EXPECT_LT(depth_term, 0.1);
  EXPECT_LT(coordinate_term, 0.1);
  EXPECT_LT(probability_term, 0.1);
  EXPECT_DOUBLE_EQ(energy.Evaluate(frame.observation(), frame.truth),
                   BrachmannEnergy::Combine(residuals, energy.config()));
}

TEST(BrachmannEnergyTest, PoseOutsideTheImageGetsTheMaximum) {
  const SyntheticFrame frame = OccludedFrame();
  BrachmannEnergyConfig config;
  config.depth_weight = 1.0;
  config.coordinate_weight = 2.0;
  config.probability_weight = 0.5;
  BrachmannEnergy energy(config);
  const Observation observation = frame.observation();
  const double truth_energy = energy.Evaluate(observation, frame.truth);
  ASSERT_DOUBLE_EQ(energy.max_energy(), 3.5);
  const Eigen::Matrix3d& r = frame.truth.rotation();
  // Far to the left of the image, behind the camera, and too close.
  for (const Eigen::Vector3d& t :
       {Eigen::Vector3d(-3000, 0, 650), Eigen::Vector3d(0, 0, -650),
        Eigen::Vector3d(0, 0, 0.5)}) {
    EXPECT_DOUBLE_EQ(energy.Evaluate(observation, Pose(r, t)),
                     energy.max_energy())
        << t.transpose();
  }
  // Half out of the image (its centre on the left border): the pixels out
  // of it are counted, and cost as much as the mismatch inside.
  const Pose half_out(
      r,
      Eigen::Vector3d(-frame.camera.cx() * 650.0 / frame.camera.fx(), 0, 650));
  const BrachmannResiduals residuals =
      energy.ComputeResiduals(observation, half_out);
  EXPECT_GT(residuals.outside_px, residuals.mask_px / 4);
  EXPECT_LT(residuals.outside_px, residuals.mask_px * 3 / 4);
  EXPECT_GT(energy.Evaluate(observation, half_out), truth_energy + 1.0);
}

TEST(BrachmannEnergyTest, RejectsBadConfigAndObservation) {
  BrachmannEnergyConfig config;
  config.depth_weight = -1.0;
  EXPECT_THROW(BrachmannEnergy{config}, Error);
  config = BrachmannEnergyConfig();
  config.min_probability = 1.0;
  EXPECT_THROW(BrachmannEnergy{config}, Error);
  BrachmannEnergy energy((BrachmannEnergyConfig()));
  EXPECT_THROW(energy.Evaluate(Observation(), Pose()), Error);
}

TEST(EnergyFactoryTest, MakesBrachmannAndNamesTheKnownOnes) {
  const std::unique_ptr<Energy> energy =
      MakeEnergy("brachmann", EnergyFactoryConfig());
  EXPECT_NE(dynamic_cast<BrachmannEnergy*>(energy.get()), nullptr);
  try {
    MakeEnergy("nonsense", EnergyFactoryConfig());
    FAIL() << "no error for an unknown energy";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("brachmann"), std::string::npos);
  }
}

}  // namespace
}  // namespace posesynth

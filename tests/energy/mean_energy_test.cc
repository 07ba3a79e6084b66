// MeanEnergy: the mean of its experts' energies, pose by pose and in a
// batch, at the sum of their costs, or their sum with given weights;
// refused without experts, with a null one and with weights that do not fit.
#include "posesynth/energy/mean_energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "posesynth/core/error.h"

namespace posesynth {
namespace {

// E(H) = slope * t_x + offset, one evaluation and one render per pose.
class LinearEnergy : public Energy {
 public:
  LinearEnergy(double slope, double offset) : slope_(slope), offset_(offset) {}
  double Evaluate(const Observation& /*observation*/,
                  const Pose& pose) override {
    ++cost_.evaluations;
    ++cost_.renders;
    return slope_ * pose.translation_mm().x() + offset_;
  }

 private:
  double slope_, offset_;
};

MeanEnergy TwoLinearExperts() {
  std::vector<std::unique_ptr<Energy>> experts;
  experts.push_back(std::make_unique<LinearEnergy>(1.0, 0.0));
  experts.push_back(std::make_unique<LinearEnergy>(-3.0, 10.0));
  return MeanEnergy(std::move(experts));
}

Pose AtX(double x_mm) {
  return Pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x_mm, 0.0, 500.0));
}

TEST(MeanEnergyTest, IsTheMeanOfItsExpertsPoseByPoseAndInABatch) {
  MeanEnergy energy = TwoLinearExperts();
  const Observation observation;
  // (x + (-3x + 10)) / 2 = 5 - x.
  EXPECT_DOUBLE_EQ(energy.Evaluate(observation, AtX(2.0)), 3.0);
  const std::vector<double> batch =
      energy.EvaluateBatch(observation, {AtX(0.0), AtX(4.0), AtX(-1.0)});
  EXPECT_EQ(batch, (std::vector<double>{5.0, 1.0, 6.0}));
}

TEST(MeanEnergyTest, CostsWhatItsExpertsCost) {
  MeanEnergy energy = TwoLinearExperts();
  const Observation observation;
  energy.Evaluate(observation, AtX(0.0));
  energy.EvaluateBatch(observation, {AtX(0.0), AtX(1.0)});
  EXPECT_EQ(energy.cost().evaluations, 6);
  EXPECT_EQ(energy.cost().renders, 6);
  energy.ResetCost();
  energy.Evaluate(observation, AtX(0.0));
  EXPECT_EQ(energy.cost().evaluations, 2);
}

TEST(MeanEnergyTest, WithWeightsIsTheWeightedSumOfItsExperts) {
  std::vector<std::unique_ptr<Energy>> experts;
  experts.push_back(std::make_unique<LinearEnergy>(1.0, 0.0));
  experts.push_back(std::make_unique<LinearEnergy>(-3.0, 10.0));
  MeanEnergy energy(std::move(experts), {1.0, 0.5});
  const Observation observation;
  // x + 0.5 (-3x + 10) = 5 - 0.5 x.
  EXPECT_DOUBLE_EQ(energy.Evaluate(observation, AtX(2.0)), 4.0);
  EXPECT_EQ(energy.EvaluateBatch(observation, {AtX(0.0), AtX(4.0)}),
            (std::vector<double>{5.0, 3.0}));
}

TEST(MeanEnergyTest, RefusesWeightsThatDoNotFitItsExperts) {
  for (const std::vector<double>& weights : std::vector<std::vector<double>>{
           {1.0}, {1.0, 1.0, 1.0}, {1.0, -0.5}, {1.0, std::nan("")}}) {
    std::vector<std::unique_ptr<Energy>> experts;
    experts.push_back(std::make_unique<LinearEnergy>(1.0, 0.0));
    experts.push_back(std::make_unique<LinearEnergy>(1.0, 0.0));
    EXPECT_THROW(MeanEnergy(std::move(experts), weights), Error)
        << weights.size() << " weights, the last " << weights.back();
  }
}

TEST(MeanEnergyTest, RefusesNoExpertsAndANullOne) {
  EXPECT_THROW(MeanEnergy({}), Error);
  std::vector<std::unique_ptr<Energy>> experts;
  experts.push_back(nullptr);
  EXPECT_THROW(MeanEnergy(std::move(experts)), Error);
}

}  // namespace
}  // namespace posesynth

// CnnPrecision::kBFloat16 on realistic inputs: the six channels of an LM-O
// model rendered at poses around the truth of a generated frame
// (synthetic_frame_testing.h), partly occluded, through the paper-size
// network as training starts (random weights, last layer x1000) and through
// the shipped demo network (trained). Prints how far the bfloat16 energies
// lie from the float32 ones; where the CPU has no AVX512-BF16, checks that
// the option is refused instead.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"
#include "posesynth/energy/cnn_energy.h"
#include "synthetic_frame_testing.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::PerturbedPose;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

struct Difference {
  double max_relative = 0.0;     // max_k |E16_k - E32_k| / |E32_k|
  double median_relative = 0.0;  // median_k of the same
  double max_of_range = 0.0;     // max_k |E16_k - E32_k| / (max E32 - min E32)
  bool same_best = false;        // the same pose has the lowest energy
  // (second lowest E32 - lowest E32) / (max E32 - min E32): how near a tie.
  double best_gap_of_range = 0.0;
};

Difference Compare(const std::vector<double>& e32,
                   const std::vector<double>& e16) {
  Difference d;
  const auto [low, high] = std::minmax_element(e32.begin(), e32.end());
  std::vector<double> relative;
  for (size_t k = 0; k < e32.size(); ++k) {
    const double delta = std::abs(e16[k] - e32[k]);
    relative.push_back(delta / std::abs(e32[k]));
    d.max_of_range = std::max(d.max_of_range, delta / (*high - *low));
  }
  std::sort(relative.begin(), relative.end());
  d.max_relative = relative.back();
  d.median_relative = relative[relative.size() / 2];
  d.same_best = std::min_element(e16.begin(), e16.end()) - e16.begin() ==
                low - e32.begin();
  std::vector<double> sorted = e32;
  std::sort(sorted.begin(), sorted.end());
  d.best_gap_of_range = (sorted[1] - sorted[0]) / (*high - *low);
  return d;
}

class CnnEnergyBFloat16Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ConfigureAllocatorForTorch(2); }

  CnnEnergyBFloat16Test() : frame_(MakeSyntheticFrame(Options())) {
    Rng rng(4);
    poses_.push_back(frame_.truth);
    for (int k = 1; k < 32; ++k) {
      poses_.push_back(PerturbedPose(frame_.truth, rng.Uniform(0, 30),
                                     rng.Uniform(0, 40), &rng));
    }
  }
  static SyntheticFrameOptions Options() {
    SyntheticFrameOptions options;
    options.obj_id = 5;
    options.occluder_obj_id = 9;
    options.outlier_fraction = 0.2;
    return options;
  }

  // The energies of poses_ in float32 and in bfloat16, through one network.
  Difference Measure(std::shared_ptr<EnergyNetwork> network,
                     const std::string& name) {
    CnnEnergyConfig config;
    config.max_triangles = 2000;
    CnnEnergy energy(network, config);
    const CnnInput input = energy.MakeInput(frame_.observation(), poses_);
    const std::vector<double> e32 = network->Forward(input);
    network->SetForwardPrecision(CnnPrecision::kBFloat16);
    const std::vector<double> e16 = network->Forward(input);
    network->SetForwardPrecision(CnnPrecision::kFloat32);
    EXPECT_EQ(network->Forward(input), e32);
    const Difference d = Compare(e32, e16);
    std::cout << "bfloat16 vs float32, " << name << ", " << poses_.size()
              << " poses: relative difference max " << d.max_relative
              << ", median " << d.median_relative
              << ", max difference / energy range " << d.max_of_range
              << ", same lowest-energy pose " << (d.same_best ? "yes" : "no")
              << " (the two lowest " << d.best_gap_of_range
              << " of the range apart)"
              << "\n";
    RecordProperty(name + "_max_relative_difference",
                   std::to_string(d.max_relative));
    return d;
  }

  SyntheticFrame frame_;
  std::vector<Pose> poses_;
};

TEST_F(CnnEnergyBFloat16Test, EnergiesStayCloseToFloat32) {
  if (!EnergyNetwork::BFloat16Supported()) {
    Rng rng(1);
    EnergyNetwork network(CnnArchitecture(), rng);
    EXPECT_THROW(network.SetForwardPrecision(CnnPrecision::kBFloat16), Error);
    EXPECT_EQ(network.forward_precision(), CnnPrecision::kFloat32);
    return;
  }
  Rng rng(1);
  auto paper = std::make_shared<EnergyNetwork>(CnnArchitecture(), rng);
  paper->ScaleOutputLayer(1000.0);
  const Difference initial = Measure(paper, "paper_size_initial");
  const Difference trained =
      Measure(std::make_shared<EnergyNetwork>(EnergyNetwork::Load(
                  POSESYNTH_SOURCE_DIR "/models/cnn_demo_lmo.pscnn")),
              "demo_trained");
  // Measured on Zen 5 (docs/performance.md): median relative differences
  // of 1.9% (initial) and 0.35% (trained), at most 3% of the energies'
  // range. An energy near 0 makes the largest relative difference
  // meaningless. The trained network chooses the same lowest-energy pose
  // (its two lowest 13% of the range apart, bfloat16 off by 0.4%); the
  // untrained one's two lowest are 1.2% apart, within bfloat16's 3%, and
  // which wins changed when the renders moved by 1e-4 mm (WindowRasterizer
  // for OSMesa): a tie, not a property of the precision.
  for (const Difference& d : {initial, trained}) {
    EXPECT_LT(d.median_relative, 0.05);
    EXPECT_LT(d.max_of_range, 0.06);
  }
  EXPECT_TRUE(trained.same_best);
  // Not by luck: its two lowest lie further apart than bfloat16 can move
  // both.
  EXPECT_GT(trained.best_gap_of_range, 2 * trained.max_of_range);
}

}  // namespace
}  // namespace posesynth

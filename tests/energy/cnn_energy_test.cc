#include "posesynth/energy/cnn_energy.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "posesynth/cnn/torch_runtime.h"
#include "posesynth/core/error.h"
#include "posesynth/core/se3.h"
#include "posesynth/energy/mean_energy.h"
#include "posesynth/energy/window.h"

namespace posesynth {
namespace {

constexpr double kHalfSideMm = 30.0;
constexpr int kInputPx = 40;

// A 60 mm cube centred at the object origin.
ObjectModel Cube() {
  ObjectModel model;
  model.obj_id = 1;
  const double h = kHalfSideMm;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f v((i & 1) ? h : -h, (i & 2) ? h : -h,
                            (i & 4) ? h : -h);
    model.mesh.vertices_mm.push_back(v);
    model.mesh.normals.push_back(v.normalized());
    model.mesh.colors.push_back(Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  }
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces) {
    model.mesh.triangles.emplace_back(f[0], f[1], f[2]);
    model.mesh.triangles.emplace_back(f[0], f[2], f[3]);
  }
  model.info.diameter_mm = 2.0 * std::sqrt(3.0) * h;
  return model;
}

CnnArchitecture TinyArchitecture() {
  CnnArchitecture a;
  a.input_size_px = kInputPx;
  a.conv1 = a.conv2 = a.conv3 = 3;
  a.conv4 = a.fc1 = a.fc2 = 4;
  return a;
}

// A hand-made frame: a wall at 650 mm with no depth left of column 70; the
// combined probability 0.25; tree 0 (p = 0.3) predicts (5, 0, 0) mm
// everywhere, tree 1 (p = 0.6) predicts (0, 0, 0) mm except from column 85
// on, where it holds no coordinate.
// A copy of the network whose weights file says brachmann_weight alpha
// (written and read back, as posesynth_train_cnn and posesynth_estimate do).
std::shared_ptr<EnergyNetwork> ResidualCopy(const EnergyNetwork& network,
                                            double alpha) {
  const std::string path =
      ::testing::TempDir() + "/residual_" + std::to_string(getpid()) + ".pscnn";
  network.Save(path);
  EnergyNetwork copy = EnergyNetwork::Load(path);
  copy.SetBrachmannWeight(alpha);
  copy.Save(path);
  auto loaded = std::make_shared<EnergyNetwork>(EnergyNetwork::Load(path));
  std::remove(path.c_str());
  return loaded;
}

class CnnEnergyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ConfigureAllocatorForTorch(2); }

  CnnEnergyTest()
      : camera_(200, 200, 80, 60, 160, 120),
        model_(Cube()),
        depth_(120, 160, CV_32FC1, cv::Scalar(650.0f)) {
    depth_.colRange(0, 70).setTo(0.0f);
    prediction_.obj_id = 1;
    prediction_.probability = cv::Mat(120, 160, CV_32FC1, cv::Scalar(0.25f));
    prediction_.tree_probability = {
        cv::Mat(120, 160, CV_32FC1, cv::Scalar(0.3f)),
        cv::Mat(120, 160, CV_32FC1, cv::Scalar(0.6f))};
    prediction_.tree_coordinates_mm = {
        cv::Mat(120, 160, CV_32FC3, cv::Scalar(5.0f, 0.0f, 0.0f)),
        cv::Mat(120, 160, CV_32FC3, cv::Scalar(0.0f, 0.0f, 0.0f))};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    prediction_.tree_coordinates_mm[1].colRange(85, 160).setTo(
        cv::Scalar(nan, nan, nan));
    observation_ = {&camera_, &depth_, &prediction_, &model_};
    Rng rng(1);
    network_ = std::make_shared<EnergyNetwork>(TinyArchitecture(), rng);
  }

  Camera camera_;
  ObjectModel model_;
  cv::Mat depth_;
  ObjectPrediction prediction_;
  Observation observation_;
  std::shared_ptr<EnergyNetwork> network_;
};

TEST_F(CnnEnergyTest, SixChannelsHaveThePaperValues) {
  CnnEnergy energy(network_, CnnEnergyConfig());
  const Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 600));
  const CnnInput input = energy.MakeInput(observation_, {pose});
  ASSERT_EQ(input.channels, 6);
  ASSERT_EQ(input.size_px, kInputPx);
  // The window is 200 * 103.9 / 600 = 34.6 px wide at the centre (80, 60),
  // sampled on 40 x 40; the cube's front face (z = 570 mm) covers the
  // middle +-10.5 px of the image, i.e. window pixels 8..31.
  const RenderWindow window = energy.Window(observation_, pose);
  EXPECT_EQ(window.output_width, kInputPx);
  EXPECT_NEAR(window.width, 200 * model_.info.diameter_mm / 600, 1e-9);
  const double d = model_.info.diameter_mm;
  auto channel = [&](int c, int row, int col) {
    return input.at(0, c, row, col);
  };
  // Centre: observed wall 650 - 600, rendered front face 570 - 600, both
  // masks +1, probability 2 * 0.25 - 1; tree 1 is most probable and its
  // coordinate (0, 0, 0) lies |(x, y, -30)| from the rendered point.
  const int mid = kInputPx / 2;
  EXPECT_FLOAT_EQ(channel(0, mid, mid), 50.0f);
  EXPECT_NEAR(channel(1, mid, mid), -30.0f, 0.05f);
  EXPECT_EQ(channel(2, mid, mid), 1.0f);
  EXPECT_EQ(channel(3, mid, mid), 1.0f);
  EXPECT_FLOAT_EQ(channel(4, mid, mid), -0.5f);
  EXPECT_GE(channel(5, mid, mid), 30.0f / d - 1e-3);
  EXPECT_LE(channel(5, mid, mid), std::sqrt(30.0 * 30 + 2 * 1.5 * 1.5) / d);
  // Window corner: background, no rendering (depth 0, mask -1, distance 0);
  // the image pixel (63, 43) lies in the hole of the depth.
  EXPECT_EQ(channel(1, 0, 0), 0.0f);
  EXPECT_EQ(channel(2, 0, 0), -1.0f);
  EXPECT_EQ(channel(5, 0, 0), 0.0f);
  EXPECT_EQ(channel(0, 0, 0), 0.0f);
  EXPECT_EQ(channel(3, 0, 0), -1.0f);
  EXPECT_EQ(channel(3, 0, kInputPx - 1), 1.0f);
  EXPECT_FLOAT_EQ(channel(0, 0, kInputPx - 1), 50.0f);
  // Right part of the face (image column >= 85): tree 1 holds no
  // coordinate there, so tree 0's (5, 0, 0) is used.
  for (int col = 0; col < kInputPx; ++col) {
    if (channel(2, mid, col) < 0) continue;
    const cv::Point q = WindowSamplePixel(window, col, mid);
    const double x_mm = (q.x - 80.0) * 570.0 / 200.0;  // on the face
    const double to_origin = std::abs(channel(5, mid, col) * d);
    if (q.x >= 85) {
      EXPECT_LT(std::abs(to_origin - std::hypot(x_mm - 5.0, 30.0)), 2.0) << col;
    } else {
      EXPECT_LT(std::abs(to_origin - std::hypot(x_mm, 30.0)), 2.0) << col;
    }
  }
}

TEST_F(CnnEnergyTest, PixelsOutsideTheImageAreUnobservedAndDisagree) {
  CnnEnergy energy(network_, CnnEnergyConfig());
  // Centre projected at column 5: the left of the window is outside.
  const Pose pose(Eigen::Matrix3d::Identity(),
                  Eigen::Vector3d((5.0 - 80.0) * 600 / 200, 0, 600));
  const CnnInput input = energy.MakeInput(observation_, {pose});
  const int mid = kInputPx / 2;
  int rendered_outside = 0;
  for (int col = 0; col < kInputPx; ++col) {
    const cv::Point q =
        WindowSamplePixel(energy.Window(observation_, pose), col, mid);
    if (q.x >= 0) continue;
    EXPECT_EQ(input.at(0, 4, mid, col), -1.0f);
    EXPECT_EQ(input.at(0, 3, mid, col), -1.0f);
    EXPECT_EQ(input.at(0, 0, mid, col), 0.0f);
    if (input.at(0, 2, mid, col) > 0) {
      EXPECT_EQ(input.at(0, 5, mid, col), 1.0f);
      ++rendered_outside;
    }
  }
  EXPECT_GT(rendered_outside, 0);
}

TEST_F(CnnEnergyTest, BatchedEqualsSingleEvaluation) {
  CnnEnergy energy(network_, CnnEnergyConfig());
  std::vector<Pose> poses;
  for (int k = 0; k < 5; ++k) {
    poses.emplace_back(Eigen::Matrix3d::Identity(),
                       Eigen::Vector3d(4.0 * k, -3.0 * k, 580 + 10 * k));
  }
  const std::vector<double> batched = energy.EvaluateBatch(observation_, poses);
  ASSERT_EQ(batched.size(), poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_NEAR(energy.Evaluate(observation_, poses[k]), batched[k],
                1e-5 * (1 + std::abs(batched[k])));
  }
  EXPECT_NE(batched[0], batched[4]);
  EXPECT_EQ(energy.cost().evaluations, 10);
}

// posesynth's residual energy: weights with brachmann_weight alpha give
// alpha E_B + f, with E_B Brachmann's energy of the config; alpha 0 (the
// paper's) renders for the network alone.
TEST_F(CnnEnergyTest, ResidualWeightsAddBrachmannsEnergy) {
  std::vector<Pose> poses;
  for (int k = 0; k < 4; ++k) {
    poses.emplace_back(Eigen::Matrix3d::Identity(),
                       Eigen::Vector3d(6.0 * k, 2.0 * k, 600 + 15 * k));
  }
  CnnEnergyConfig config;
  config.brachmann.depth_threshold_mm = 30.0;
  CnnEnergy paper(network_, config);
  const std::vector<double> f = paper.EvaluateBatch(observation_, poses);
  EXPECT_EQ(paper.BrachmannTerm(observation_, poses),
            std::vector<double>(poses.size(), 0.0));
  EXPECT_EQ(paper.cost().renders, static_cast<int64_t>(poses.size()));

  const auto residual_network = ResidualCopy(*network_, 2.5);
  ASSERT_EQ(residual_network->header().brachmann_weight, 2.5);
  EXPECT_EQ(residual_network->Parameters(), network_->Parameters());
  CnnEnergy residual(residual_network, config);
  BrachmannEnergy brachmann(config.brachmann);
  const std::vector<double> e = residual.EvaluateBatch(observation_, poses);
  ASSERT_EQ(e.size(), poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    const double e_b = brachmann.Evaluate(observation_, poses[k]);
    EXPECT_GT(e_b, 0.0);
    EXPECT_NEAR(e[k], f[k] + 2.5 * e_b, 1e-6 * (1 + std::abs(e[k])));
  }
  // One network render and one Brachmann render per pose.
  EXPECT_EQ(residual.cost().renders, 2 * static_cast<int64_t>(poses.size()));
  EXPECT_EQ(residual.cost().evaluations, static_cast<int64_t>(poses.size()));
}

// Two networks in one CnnEnergy: the MeanEnergy of their CnnEnergys,
// alpha E_B included, at the renders of one.
TEST_F(CnnEnergyTest, SeveralNetworksAreTheMeanOfTheirEnergiesOverOneInput) {
  std::vector<Pose> poses;
  for (int k = 0; k < 4; ++k) {
    poses.emplace_back(Eigen::Matrix3d::Identity(),
                       Eigen::Vector3d(5.0 * k, -4.0 * k, 590 + 12 * k));
  }
  Rng rng(3);
  const EnergyNetwork other(TinyArchitecture(), rng);
  const auto first = ResidualCopy(*network_, 2.5);
  const auto second = ResidualCopy(other, 0.5);
  CnnEnergyConfig config;
  CnnEnergy ensemble({first, second}, config);
  std::vector<std::unique_ptr<Energy>> experts;
  experts.push_back(std::make_unique<CnnEnergy>(first, config));
  experts.push_back(std::make_unique<CnnEnergy>(second, config));
  MeanEnergy mean(std::move(experts));

  const std::vector<double> e = ensemble.EvaluateBatch(observation_, poses);
  const std::vector<double> expected = mean.EvaluateBatch(observation_, poses);
  ASSERT_EQ(e.size(), poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_NEAR(e[k], expected[k], 1e-6 * (1 + std::abs(expected[k])));
    EXPECT_NEAR(ensemble.Evaluate(observation_, poses[k]), e[k],
                1e-5 * (1 + std::abs(e[k])));
  }
  EXPECT_NE(e[0], e[3]);
  // One network render and one Brachmann render per pose, against four.
  const int64_t n = static_cast<int64_t>(poses.size());
  EXPECT_EQ(ensemble.cost().renders, 2 * 2 * n);  // the batch and one by one
  EXPECT_EQ(mean.cost().renders, 4 * n);
  const double e_b =
      BrachmannEnergy(config.brachmann).Evaluate(observation_, poses[1]);
  EXPECT_DOUBLE_EQ(ensemble.BrachmannTerm(observation_, poses)[1], 1.5 * e_b);
  // alpha is read at each evaluation: a weight set later counts.
  second->SetBrachmannWeight(1.5);
  EXPECT_DOUBLE_EQ(ensemble.BrachmannTerm(observation_, poses)[1], 2.0 * e_b);
}

TEST_F(CnnEnergyTest, SupersampledInputIsTheBoxMeanOfTheFinerGrid) {
  // A network of 20 px with supersampling 2 sees each input pixel as the
  // mean of the 2 x 2 pixels that a network of 40 px sees in the same window.
  CnnArchitecture coarse = TinyArchitecture();
  coarse.input_size_px = kInputPx / 2;
  Rng rng(5);
  auto supersampled = std::make_shared<EnergyNetwork>(coarse, rng);
  CnnInputEncoding encoding;
  encoding.depth_clip_diameters = 1.0;
  encoding.supersampling = 2;
  supersampled->SetInputEncoding(encoding);
  auto fine = std::make_shared<EnergyNetwork>(TinyArchitecture(), rng);
  encoding.supersampling = 1;
  fine->SetInputEncoding(encoding);
  CnnEnergy coarse_energy(supersampled, CnnEnergyConfig());
  CnnEnergy fine_energy(fine, CnnEnergyConfig());
  const Pose pose(SO3Exp(Eigen::Vector3d(0.2, -0.3, 0.1)),
                  Eigen::Vector3d(3, -2, 600));
  const CnnInput a = coarse_energy.MakeInput(observation_, {pose});
  const CnnInput b = fine_energy.MakeInput(observation_, {pose});
  ASSERT_EQ(a.size_px, kInputPx / 2);
  int fractional = 0;
  for (int c = 0; c < 6; ++c) {
    for (int row = 0; row < kInputPx / 2; ++row) {
      for (int col = 0; col < kInputPx / 2; ++col) {
        const float mean = 0.25f * (b.at(0, c, 2 * row, 2 * col) +
                                    b.at(0, c, 2 * row, 2 * col + 1) +
                                    b.at(0, c, 2 * row + 1, 2 * col) +
                                    b.at(0, c, 2 * row + 1, 2 * col + 1));
        EXPECT_NEAR(a.at(0, c, row, col), mean, 1e-5)
            << "channel " << c << " at " << row << ", " << col;
        // The silhouette's edge pixels: the rendered mask between -1 and 1.
        const float mask = a.at(0, c, row, col);
        if (c == 2 && mask > -1.0f && mask < 1.0f) ++fractional;
      }
    }
  }
  EXPECT_GT(fractional, 0);
  EXPECT_EQ(coarse_energy.Window(observation_, pose).output_width, kInputPx);
}

TEST_F(CnnEnergyTest, RefusesNetworksOfDifferentInputs) {
  CnnArchitecture smaller = TinyArchitecture();
  smaller.input_size_px = kInputPx / 2;
  Rng rng(4);
  const auto other_size = std::make_shared<EnergyNetwork>(smaller, rng);
  auto other_encoding =
      std::make_shared<EnergyNetwork>(TinyArchitecture(), rng);
  CnnInputEncoding clipped;
  clipped.depth_clip_diameters = 1.0;
  other_encoding->SetInputEncoding(clipped);
  EXPECT_TRUE(CnnEnergy::SameInput({network_, network_}));
  EXPECT_FALSE(CnnEnergy::SameInput({network_, other_size}));
  EXPECT_FALSE(CnnEnergy::SameInput({network_, other_encoding}));
  try {
    CnnEnergy({network_, other_size}, CnnEnergyConfig());
    ADD_FAILURE() << "networks of 40 and 20 px were accepted";
  } catch (const Error& error) {
    const std::string mm = network_->header().input_encoding.ToString();
    EXPECT_EQ(std::string(error.what()),
              "CnnEnergy: the networks take different inputs (40 px, " + mm +
                  "; 20 px, " + mm + ")");
  }
  EXPECT_THROW(CnnEnergy({network_, other_encoding}, CnnEnergyConfig()), Error);
  EXPECT_THROW(CnnEnergy(std::vector<std::shared_ptr<EnergyNetwork>>{},
                         CnnEnergyConfig()),
               Error);
  EXPECT_THROW(
      CnnEnergy(std::vector<std::shared_ptr<EnergyNetwork>>{network_, nullptr},
                CnnEnergyConfig()),
      Error);
}

TEST_F(CnnEnergyTest, RefusesMismatchedObservationAndNetwork) {
  CnnEnergy energy(network_, CnnEnergyConfig());
  cv::Mat small(60, 80, CV_32FC1, cv::Scalar(0.0f));
  Observation bad = observation_;
  bad.depth_mm = &small;
  EXPECT_THROW(energy.MakeInput(bad, {Pose()}), Error);
  CnnArchitecture five = TinyArchitecture();
  five.input_channels = 5;
  Rng rng(2);
  EXPECT_THROW(
      CnnEnergy(std::make_shared<EnergyNetwork>(five, rng), CnnEnergyConfig()),
      Error);
}

}  // namespace
}  // namespace posesynth

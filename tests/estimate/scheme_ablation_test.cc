#include "posesynth/estimate/scheme_ablation.h"

#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "../energy/synthetic_frame_testing.h"
#include "posesynth/energy/brachmann_energy.h"
#include "posesynth/estimate/refinement_scheme_factory.h"

namespace posesynth {
namespace {

using testing::MakeSyntheticFrame;
using testing::SyntheticFrame;
using testing::SyntheticFrameOptions;

class SchemeAblationTest : public ::testing::Test {
 protected:
  SchemeAblationTest() : energy_(BrachmannEnergyConfig()) {
    SyntheticFrameOptions options;
    options.obj_id = 8;  // driller
    options.outlier_fraction = 0.4;
    options.seed = 21;
    frame_ = MakeSyntheticFrame(options);
    config_.hypotheses.num_hypotheses = 24;
    config_.refinement.inlier_num_refined = 3;
    for (const std::string name : {"none", "inlier"}) {
      schemes_.push_back(MakeRefinementScheme(name, config_.refinement));
    }
  }

  SyntheticFrame frame_;
  BrachmannEnergy energy_;
  PoseEstimatorConfig config_;
  std::vector<std::unique_ptr<RefinementScheme>> schemes_;
};

TEST_F(SchemeAblationTest, OneRecordPerSchemeOnTheSameHypotheses) {
  PoseEstimator estimator(config_, energy_);
  const PoseErrors errors(frame_.model);
  const uint64_t key = AblationInstanceKey(1, 2, 0);
  const std::vector<AblationRecord> records =
      AblateSchemes(estimator, schemes_, frame_.observation(), 8, frame_.truth,
                    errors, 7, key);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].scheme, "none");
  EXPECT_EQ(records[1].scheme, "inlier");
  // The same hypotheses: the inlier scheme never ends above the best one.
  EXPECT_LE(records[1].estimate_energy, records[0].estimate_energy);
  EXPECT_GT(records[1].energy_evaluations, records[0].energy_evaluations);
  for (const AblationRecord& record : records) {
    EXPECT_EQ(record.obj_id, 8);
    EXPECT_DOUBLE_EQ(record.truth_energy,
                     energy_.Evaluate(frame_.observation(), frame_.truth));
    EXPECT_GT(record.seconds, 0.0);
  }
  // The records repeat with the seed and key.
  PoseEstimator again(config_, energy_);
  const std::vector<AblationRecord> repeated = AblateSchemes(
      again, schemes_, frame_.observation(), 8, frame_.truth, errors, 7, key);
  for (size_t s = 0; s < records.size(); ++s) {
    EXPECT_EQ(repeated[s].estimate_energy, records[s].estimate_energy);
    EXPECT_EQ(repeated[s].rotation_error_deg, records[s].rotation_error_deg);
  }
}

TEST(AblationInstanceKeyTest, DistinctForDistinctInstances) {
  std::set<uint64_t> keys;
  for (int scene = 0; scene < 3; ++scene)
    for (int image = 0; image < 300; image += 7)
      for (int gt = 0; gt < 5; ++gt)
        keys.insert(AblationInstanceKey(scene, image, gt));
  EXPECT_EQ(keys.size(), 3u * 43u * 5u);
  EXPECT_EQ(AblationInstanceKey(1, 2, 3), (1ull << 40) | (2ull << 8) | 3ull);
}

}  // namespace
}  // namespace posesynth

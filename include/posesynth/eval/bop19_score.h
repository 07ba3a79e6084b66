#pragma once

#include <map>
#include <vector>

namespace posesynth {

// The tolerances and thresholds of the BOP Challenge 2019 score (the BOP
// toolkit's scripts/eval_bop19_pose.py): a VSD error is correct below each of
// vsd_correct at each tolerance of VsdParameters::taus, MSSD below each of
// mssd_correct times the diameter, MSPD below each of mspd_correct_px times
// r = image width / 640. Ground-truth instances visible less than
// min_visib_fract are not targets.
struct Bop19Thresholds {
  // VSD's tolerances tau (fractions of the diameter; PairErrors::vsd has one
  // error per tau) and misalignment tolerance delta.
  std::vector<double> vsd_taus = {0.05, 0.10, 0.15, 0.20, 0.25,
                                  0.30, 0.35, 0.40, 0.45, 0.50};
  double vsd_delta_mm = 15.0;
  std::vector<double> vsd_correct = {0.05, 0.10, 0.15, 0.20, 0.25,
                                     0.30, 0.35, 0.40, 0.45, 0.50};
  std::vector<double> mssd_correct = {0.05, 0.10, 0.15, 0.20, 0.25,
                                      0.30, 0.35, 0.40, 0.45, 0.50};
  std::vector<double> mspd_correct_px = {5, 10, 15, 20, 25, 30, 35, 40, 45, 50};
  double min_visib_fract = 0.1;
};

// The errors of one pose estimate with respect to one ground-truth instance.
struct PairErrors {
  std::vector<double> vsd;  // one per VSD tolerance
  double mssd_mm = 0.0;
  double mspd_px = 0.0;
};

// One target of test_targets_bop19.json (an object in an image) with what
// its evaluation needs: the image's ground-truth instances of the object,
// the estimates that count (the inst_count of highest score, in decreasing
// score, ties in the results' order) and their errors.
struct TargetErrors {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  double diameter_mm = 0.0;
  int image_width = 640;
  std::vector<int> gt_index;   // the instances' places in scene_gt.json
  std::vector<bool> gt_valid;  // visible at least min_visib_fract
  std::vector<double> scores;  // per estimate
  std::vector<std::vector<PairErrors>> errors;  // [estimate][instance]
};

// Recall at each threshold, and its mean, the average recall.
struct RecallCurve {
  std::vector<double> thresholds;  // VSD: tau-major, each tau's thresholds
  std::vector<double> recalls;
  double average_recall = 0.0;
};

struct Bop19Recalls {
  RecallCurve vsd, mssd, mspd;
  // VSD's recall at each threshold, the mean over the tolerances (the same
  // average recall as vsd).
  RecallCurve vsd_over_taus;
  double ar = 0.0;      // (AR_VSD + AR_MSSD + AR_MSPD) / 3
  int num_targets = 0;  // valid ground-truth instances counted
};

// BOP 2019's scores. For each error and threshold, the estimates of each
// target are matched greedily, in decreasing score, each to the not yet
// matched valid instance of lowest error strictly below the threshold
// (pose_matching.match_poses); the recall is the matched share of the valid
// instances of all targets (0 without any). The whole set, and per object.
struct Bop19Score {
  Bop19Recalls all;
  std::map<int, Bop19Recalls> objects;  // by obj_id
};

Bop19Score ScoreBop19(const std::vector<TargetErrors>& targets,
                      const Bop19Thresholds& thresholds);

}  // namespace posesynth

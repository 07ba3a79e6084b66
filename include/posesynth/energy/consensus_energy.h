#pragma once

#include "posesynth/energy/energy.h"

namespace posesynth {

// Settings of ConsensusEnergy.
struct ConsensusEnergyConfig {
  // tau: the distance at which a correspondence stops counting (the
  // preemptive ranking's and inlier refinement's 20 mm, Brachmann 2014).
  double inlier_mm = 20.0;
  // The evidence is read on every stride_px-th pixel in both directions.
  int stride_px = 4;
};

// posesynth's consensus term, not in either paper: the share of the forest's
// evidence for the object that the pose H = (R, t) does not explain,
//   C(H) = sum_p p(c|p) 1/|T| sum_t rho(|R y_t(p) + t - x(p)| / tau)
//          / sum_p p(c|p),   rho(r) = min(r^2, 1),
// over the pixels p of a stride grid with p(c|p) > 0 and observed depth, with
// y_t(p) the coordinate of tree t (missing: rho = 1), x(p) the camera point of
// the observed depth. C lies in [0, 1]; C = 0 when no pixel holds evidence.
//
// Brachmann's energy compares inside the rendered mask of H: it asks whether
// what H covers looks like the object, not whether H covers what looks like
// it. C asks the second: a pose that fits a small consistent patch of the
// object's evidence leaves the rest unexplained. It is the expectation of the
// preemptive ranking's consensus count (preemptive_ranking.h), truncated
// quadratic instead of a step so that it is continuous in H for the Ceres
// stage. Nothing is rendered: one transform per pixel and tree.
class ConsensusEnergy : public Energy {
 public:
  // Throws posesynth::Error on inlier_mm <= 0 or stride_px < 1.
  explicit ConsensusEnergy(const ConsensusEnergyConfig& config);

  // Throws posesynth::Error when the observation lacks its camera, depth or
  // prediction, or when their sizes differ.
  double Evaluate(const Observation& observation, const Pose& pose) override;
  std::vector<double> EvaluateBatch(const Observation& observation,
                                    const std::vector<Pose>& poses) override;

 private:
  ConsensusEnergyConfig config_;
};

}  // namespace posesynth

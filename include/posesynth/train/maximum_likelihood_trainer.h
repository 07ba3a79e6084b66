#pragma once

#include <functional>
#include <string>
#include <vector>

#include "posesynth/cnn/cnn_input.h"
#include "posesynth/cnn/energy_network.h"
#include "posesynth/core/pose.h"
#include "posesynth/core/rng.h"
#include "posesynth/core/se3.h"
#include "posesynth/train/learning_rate_schedule.h"
#include "posesynth/train/metropolis_sampler.h"
#include "posesynth/train/training_checkpoint.h"

namespace posesynth {

// One labelled training image (x_i, H_i) as the trainer sees it: the ground
// truth pose and how to make the network inputs of poses on that image
// (CnnEnergy::MakeInput on the image's observation).
struct TrainingExample {
  Pose ground_truth;
  std::function<CnnInput(const std::vector<Pose>&)> make_input;
  // The part of the energy that training leaves fixed, per pose, added to
  // the network's output wherever the trainer evaluates E (the chain, the
  // logged energies): alpha E_B of posesynth's residual energy
  // (CnnEnergy::BrachmannTerm). Empty: none (the paper's energy). It adds
  // nothing to the gradient, whose every term is d f / d theta.
  std::function<std::vector<double>(const std::vector<Pose>&)> fixed_energy;
  // The tangent steps that move the truth's silhouette by about one pixel
  // along each axis (PixelScaleTangentSteps at ground_truth); zero when
  // unknown. NearTruthRanking::sigma_px draws its poses on this scale.
  Vector6d pixel_tangent_steps = Vector6d::Zero();
  // The inputs of poses on the image with its observed depth moved by
  // shift_mm along the viewing rays (ShiftedDepth); empty when unknown.
  // DepthShiftRanking needs it.
  std::function<CnnInput(const std::vector<Pose>&, double shift_mm)>
      make_shifted_input;
};

// A weighted set of poses whose weighted energy sum has the gradient of the
// per-image loss  L = -ln p(H_gt | x) + ln Z  estimated from samples,
//   dL/dtheta = dE(H_gt)/dtheta - (1/N) sum_k dE(H_k)/dtheta
// (Krull et al. 2015, Eq. 4-5, negated for descent): poses[0] = H_gt with
// weight +1, then each distinct sample with weight -(its count)/N (a
// rejected proposal repeats the previous state, so equal states are merged
// and their gradient computed once).
struct LikelihoodGradientBatch {
  std::vector<Pose> poses;
  std::vector<double> weights;
};
LikelihoodGradientBatch MakeLikelihoodGradientBatch(
    const Pose& ground_truth, const std::vector<Pose>& samples);
// The same with the truth known up to a spread: poses[0..P-1] = the P
// positives, weight +1/P each, then the samples as above, so that the
// gradient is  (1/P) sum_p dE(H_p) - (1/N) sum_k dE(H_k).
LikelihoodGradientBatch MakeLikelihoodGradientBatch(
    const std::vector<Pose>& positives, const std::vector<Pose>& samples);

// posesynth's addition: the likelihood of a truth known only up to a small
// spread. `count` poses stand for H_gt: H_gt itself and count - 1 draws of
// the Metropolis proposal with `sigmas` around it (rotation exp(e) R_gt,
// translation t_gt + d). Maximum likelihood of the exact truth makes the
// energy's basin as narrow as the network can (every sample near it is
// pushed up), narrower than the error of the hypotheses that must fall into
// it; the spread keeps it at least as wide as `sigmas`. count 1: the paper.
struct TruthSpread {
  int count = 1;
  ProposalSigmas sigmas{0.05, 5.0};
};

// posesynth's addition: the likelihood of the truth among the search's
// wrong candidates. The paper's samples come from a chain that starts at
// the inference result and stays within ~0.3 rad of it, so the energy is
// shaped there only, while the search ranks hypotheses that are far from
// it (docs/cnn_energy.md: the trained CNN's misses lie a median of 128
// degrees away). With S the search's poses that the criterion calls wrong
// and Z restricted to {H_gt} u S,
//   L_S = E(H_gt) + ln( exp(-E(H_gt)) + sum_{H in S} exp(-E(H)) ),
//   dL_S/dtheta = (1 - w_gt) dE(H_gt)/dtheta - sum_{H in S} w_H dE(H)/dtheta,
// w = softmax(-E) over {H_gt} u S: the hardest wrong candidates are pushed
// up and the truth down until the truth's share w_gt nears 1. Returned as a
// batch (poses[0] = H_gt, then S) for AccumulateGradient, from the energies
// E(H_gt), E(S) the network gives before the step; w_gt in *truth_share.
LikelihoodGradientBatch MakeSearchLikelihoodBatch(
    const Pose& ground_truth, const std::vector<Pose>& wrong_candidates,
    const std::vector<double>& energies, double* truth_share);
// The same with the search's correct poses P as positives beside H_gt
// (positives[0] = H_gt): the likelihood that the inference lands on a
// correct pose rather than exactly on H_gt,
//   L_S = -ln sum_{p in P} exp(-E(p)) + ln sum_{H in P u S} exp(-E(H)),
//   dL_S/dtheta = sum_{p in P} (q_p - w_p) dE(p)/dtheta
//                 - sum_{H in S} w_H dE(H)/dtheta,
// q = softmax(-E) over P, w over P u S; energies of P then S; the positives'
// share sum_p w_p in *positive_share. P = {H_gt}: the above.
LikelihoodGradientBatch MakeSearchLikelihoodBatch(
    const std::vector<Pose>& positives,
    const std::vector<Pose>& wrong_candidates,
    const std::vector<double>& energies, double* positive_share);

// posesynth's addition: the order of poses near the truth. Maximum
// likelihood asks only that E(H_gt) be low against the chain's samples; the
// learned energy's minimum ends a pixel or two off the truth
// (docs/cnn_energy_probe.md), where continuous refinement needs it ordered.
// Each step draws `pairs` poses H_far around H_gt (the proposal with
// `sigmas`) and for each H_near at a uniform fraction u of the way from H_gt
// to it (InterpolatePose), and adds the gradient of
//   L_R = (weight / pairs) sum softplus(E(H_near) - E(H_far)),
//   dL_R/dtheta = (weight / pairs) sum s (dE(H_near) - dE(H_far)),
// s = sigmoid(E(H_near) - E(H_far)): the nearer pose is asked to have the
// lower energy. pairs 0: the paper's gradient only.
// With sigma_px > 0, H_far is drawn on the pixel scale of each axis instead
// (DrawFarPose), so that depth, whose pixel is 10-20 mm at a metre, is
// ordered as finely as the lateral axes (a pixel there is 1-2 mm).
struct NearTruthRanking {
  int pairs = 0;
  ProposalSigmas sigmas{0.05, 10.0};
  double weight = 1.0;
  double sigma_px = 0.0;
};
// posesynth's addition: the truth scored on its own observation against the
// same observation moved along the viewing rays. The learned energies
// forgive an observed surface in front of the rendered one far more than
// one behind it (docs/cnn_energy_probe.md: the depth-shift probe), which puts
// their minimum behind the truth. Each step draws `pairs` shifts
// k_j = +-u max_shift_px depth pixels (u ~ U(0, 1], the sign by a coin; a
// depth pixel is pixel_tangent_steps[5]) and adds the gradient of
//   L_D = (weight / pairs) sum_j softplus(f(H_gt | x) - f(H_gt | x + k_j)),
// the network's output f alone (a fixed part, if any, is left out): the
// truth must score lower on its own depth than on one moved either way.
// With move_pose, the pose moves instead of the observation,
//   L_D = (weight / pairs) sum_j softplus(f(H_gt | x) - f(H_gt + k_j e_z | x)),
// H_gt + k e_z the truth's translation moved k depth pixels along the
// camera's z axis: window, silhouette, the forest's sampled prediction and
// the depth channels move together, as along the probe's tz profile (the
// observed depth alone leaves the coordinate channel's offset:
// docs/cnn_energy_probe.md, channel swaps). pairs 0: none.
struct DepthShiftRanking {
  int pairs = 0;
  double max_shift_px = 3.0;
  double weight = 1.0;
  bool move_pose = false;
};

// The farther pose of one pair around `truth`: with ranking.sigma_px > 0,
//   H_far = Plus_S(H_gt, sigma_px n),  n ~ N(0, I_6),
// on ScaledSo3R3Manifold with S = diag(pixel_tangent_steps), about sigma_px
// pixels of motion along each of the Ceres stage's tangent axes; otherwise
// a draw of MetropolisProposal(ranking.sigmas). Throws posesynth::Error for
// sigma_px > 0 with a non-positive step.
Pose DrawFarPose(const NearTruthRanking& ranking, const Pose& truth,
                 const Vector6d& pixel_tangent_steps, Rng& rng);
// The batch of L_R's gradient for pairs (near[k], far[k]) of energies
// e_near[k], e_far[k] before the step.
LikelihoodGradientBatch MakeNearRankingBatch(const std::vector<Pose>& near,
                                             const std::vector<Pose>& far,
                                             const std::vector<double>& e_near,
                                             const std::vector<double>& e_far,
                                             double weight);

// How the SGD step follows the gradient g of the per-image loss.
enum class StepRule {
  kSgd,              // theta <- theta - rate g (Sec. 4.2, the paper)
  kLayerNormalized,  // EnergyNetwork::LayerNormalizedStep (posesynth's)
};
// "sgd" / "layer_normalized"; throws posesynth::Error on another name.
StepRule ParseStepRule(const std::string& name);

// What a Validator measured: percent of correct poses over `instances`
// validation frames.
struct Validation {
  double accuracy_percent = 0.0;
  int instances = 0;
};

struct TrainerConfig {
  MetropolisConfig metropolis;
  LearningRateSchedule schedule;
  StepRule step_rule = StepRule::kSgd;
  TruthSpread truth_spread;
  // At most this many of the search's wrong candidates (ChainStart) enter
  // each step's gradient through L_S (MakeSearchLikelihoodBatch), added to
  // the chain's likelihood gradient. 0: the paper's gradient only.
  int search_negatives = 0;
  // With search negatives, at most this many of the search's correct poses
  // (ChainStart) join H_gt as positives of L_S. 0: H_gt alone.
  int search_positives = 0;
  NearTruthRanking near_ranking;
  DepthShiftRanking depth_ranking;
  int num_steps = 100;
  // posesynth's addition: the average of the iterates (Polyak and Juditsky
  // 1992). After every step s > average_from_step the running mean
  //   theta_bar <- theta_bar + (theta_s - theta_bar) / n,
  //   n = s - average_from_step,
  // is updated; validation then scores theta_bar (only averaged weights
  // compete for the best), and the run yields the final theta_bar
  // (ResultParameters), not the best validated one. One image per step
  // makes each step's gradient a one-sample estimate, so the last iterate,
  // and the best of a few validations on 25 images, is as much noise as
  // recipe (docs/cnn_energy_probe.md: five draws of one recipe span 35 of
  // 400 instances); the mean of the iterates keeps their common direction
  // and averages the noise out. -1: none (the paper).
  int average_from_step = -1;
  // Validation after every validation_interval steps (Sec. 4.2: every 5th).
  int validation_interval = 5;
  // Written after every step; a run finding it resumes from it. Empty: no
  // checkpoints.
  std::string checkpoint_path;
};

// The maximum-likelihood training of the CNN energy (Krull et al. 2015,
// Sec. 3.4 and 4.2). Step t:
//   1. draw a training image i uniformly;
//   2. start a Metropolis chain at the inference result with the current
//      weights (ChainInitializer), run 130 steps, keep the last 100;
//   3. theta <- theta - rate_t (dE(H_gt) - mean_k dE(H_k))
//      (MakeLikelihoodGradientBatch, LearningRateSchedule; or the
//      layer-normalised step of that gradient, StepRule), with
//      search_negatives > 0 plus the gradient of L_S, with
//      near_ranking.pairs > 0 plus that of L_R;
// and after every validation_interval steps the percent of correct poses on
// the validation set (Validator); the weights with the highest percentage
// are kept as the best (with average_from_step, of the averaged weights,
// and the run yields the final average). The network passed in is trained
// in place; the caller sets its initial weights (e.g. ScaleOutputLayer(1000)).
class MaximumLikelihoodTrainer {
 public:
  // Where the inference with the current weights ends on an image: the
  // chain's start (Sec. 3.4 "Initialization") and the search's poses that
  // the criterion calls wrong and correct, lowest energy first (used only
  // with search_negatives > 0 and search_positives > 0; may be empty).
  struct ChainStart {
    Pose pose;
    std::vector<Pose> wrong_candidates;
    std::vector<Pose> right_candidates;
  };
  using ChainInitializer = std::function<ChainStart(int example, Rng& rng)>;
  // The validation images estimated correctly with the current weights.
  using Validator = std::function<Validation()>;

  // Throws posesynth::Error on an empty example set or a bad config.
  MaximumLikelihoodTrainer(const TrainerConfig& config, EnergyNetwork& network,
                           std::vector<TrainingExample> examples,
                           ChainInitializer initializer, Validator validator);

  // Runs until config.num_steps steps are done or max_steps more were taken
  // (max_steps < 0: no limit), and returns the state. With a checkpoint
  // path that exists, first resumes from it (weights, step, rng, best
  // weights, average, log; throws posesynth::Error naming the file when its
  // average is not the one average_from_step asks for at its step);
  // otherwise starts at step 0 from the network's weights
  // and Rng(seed). on_start is called once before the first step with the
  // steps already done (0 when not resumed), on_step after each step with
  // its log row.
  TrainingState Run(
      uint64_t seed, int max_steps = -1,
      const std::function<void(const TrainingLogRow&)>& on_step = nullptr,
      const std::function<void(int steps_done)>& on_start = nullptr);

  // One SGD step on image `example`: chain, gradient, update.
  TrainingLogRow Step(int step, int example, Rng& rng);

 private:
  // Adds L_D's gradient (DepthShiftRanking) for one example; own's first
  // image is the example's truth on its own depth.
  void AddDepthRanking(const TrainingExample& training, const CnnInput& own,
                       Rng& rng);

  TrainerConfig config_;
  EnergyNetwork& network_;
  std::vector<TrainingExample> examples_;
  ChainInitializer initializer_;
  Validator validator_;
  MetropolisSampler sampler_;
};

}  // namespace posesynth

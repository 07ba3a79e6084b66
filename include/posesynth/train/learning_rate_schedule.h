#pragma once

namespace posesynth {

// The learning rate of Krull et al. 2015, Sec. 4.2 (after Bottou 2012):
// "proportional to  gamma_t = gamma0 / (1 + gamma0 lambda t)", adjusted
// after every validation cycle of steps_per_cycle SGD steps. So t is the
// index of the cycle the step belongs to, t = floor(step / steps_per_cycle),
// and the step taken is
//   theta <- theta - scale * gamma_t * g,
// with g the gradient of the negative log-likelihood of one training image
// and `scale` the proportionality constant the paper leaves open (set in the
// config: the energies of a network with its last layer scaled by 1000
// need a small one).
struct LearningRateSchedule {
  double gamma0 = 10.0;
  double lambda = 0.5;
  double scale = 1e-4;
  int steps_per_cycle = 5;

  // Throws posesynth::Error on non-positive gamma0, scale or
  // steps_per_cycle, or negative lambda.
  void Validate() const;
  double Gamma(int cycle) const;  // gamma0 / (1 + gamma0 lambda cycle)
  double Rate(int step) const;    // scale * Gamma(step / steps_per_cycle)
};

}  // namespace posesynth

#pragma once
// Bias of a sensor: a constant part plus a first-order Gauss-Markov part b with
// stationary standard deviation sigma and correlation time tau:
//   b(t + dt) = phi b(t) + sigma sqrt(1 - phi^2) w,  phi = exp(-dt / tau),  w ~ N(0, 1),
// exact for any dt; b(t0) ~ N(0, sigma^2) at the first sample, so the process is
// stationary from the start (Var b = sigma^2 at every sample).

#include <Eigen/Dense>

#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

class Bias {
 public:
  Bias(Eigen::VectorXd constant, Eigen::VectorXd gauss_markov_sigma, double tau,
       std::uint64_t seed);

  // Total bias at time t (s); t must not decrease between calls.
  Eigen::VectorXd at(double t);
  const Eigen::VectorXd& gauss_markov() const { return state_; }

 private:
  Eigen::VectorXd constant_;
  Eigen::VectorXd sigma_;
  double tau_;
  Rng rng_;
  bool started_ = false;
  double last_t_ = 0.0;
  Eigen::VectorXd state_;
};

}  // namespace kfloc::sensors

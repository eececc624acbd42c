#include "kfloc/sensors/bias.hpp"

#include <cmath>
#include <stdexcept>

namespace kfloc::sensors {

Bias::Bias(Eigen::VectorXd constant, Eigen::VectorXd gauss_markov_sigma, double tau,
           std::uint64_t seed)
    : constant_(std::move(constant)),
      sigma_(std::move(gauss_markov_sigma)),
      tau_(tau),
      rng_(seed),
      state_(Eigen::VectorXd::Zero(constant_.size())) {
  if (constant_.size() != sigma_.size()) throw std::invalid_argument("bias sizes differ");
  if (!(tau > 0.0)) throw std::invalid_argument("Gauss-Markov tau must be > 0");
}

Eigen::VectorXd Bias::at(double t) {
  if (!started_) {
    for (Eigen::Index i = 0; i < state_.size(); ++i) state_[i] = sigma_[i] * standard_normal(rng_);
    started_ = true;
  } else {
    const double phi = std::exp(-std::max(t - last_t_, 0.0) / tau_);
    const double drive = std::sqrt(1.0 - phi * phi);
    for (Eigen::Index i = 0; i < state_.size(); ++i) {
      state_[i] = phi * state_[i] + sigma_[i] * drive * standard_normal(rng_);
    }
  }
  last_t_ = t;
  return constant_ + state_;
}

}  // namespace kfloc::sensors

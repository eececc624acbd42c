#include "kfloc/sensors/correlated_noise.hpp"

#include <stdexcept>

namespace kfloc::sensors {

CorrelatedNoise::CorrelatedNoise(Eigen::VectorXd sigma, double t_gap, std::uint64_t seed)
    : sigma_(std::move(sigma)), t_gap_(t_gap), rng_(seed), unit_(sigma_.size()) {
  if (!(t_gap > 0.0)) throw std::invalid_argument("correlated noise t_gap must be > 0");
  redraw();
}

void CorrelatedNoise::redraw() {
  for (Eigen::Index i = 0; i < unit_.size(); ++i) unit_[i] = standard_normal(rng_);
}

Eigen::VectorXd CorrelatedNoise::at(double t) {
  // t_update = epoch * t_gap is recomputed rather than accumulated, so every process
  // switches epochs at exactly the same instants.
  while (t > static_cast<double>(epoch_ + 1) * t_gap_) {
    ++epoch_;
    redraw();
  }
  return sigma_.cwiseProduct(unit_);
}

}  // namespace kfloc::sensors

#pragma once
// Noise correlated in time (thesis Table 2.8): a term n_c ~ N(0, sigma_c) that is drawn
// once per epoch of length t_gap and added to every measurement inside the epoch:
//   while t_s > t_update + t_gap:  t_update += t_gap, redraw n_c.
// The epochs start at t = 0 (mission start), t_update = k t_gap. Two instances built
// with the same seed and t_gap produce the same term at the same times, which is how
// several sensors in separate processes share one term (e.g. all ranges): their seeds
// derive from the group name, and each scales the common unit draw by its own sigma.

#include <Eigen/Dense>
#include <cstdint>

#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

class CorrelatedNoise {
 public:
  CorrelatedNoise(Eigen::VectorXd sigma, double t_gap, std::uint64_t seed);

  // The term at time t (s); t must not decrease between calls.
  Eigen::VectorXd at(double t);
  std::int64_t epoch() const { return epoch_; }

 private:
  void redraw();

  Eigen::VectorXd sigma_;
  double t_gap_;
  Rng rng_;
  std::int64_t epoch_ = 0;
  Eigen::VectorXd unit_;
};

}  // namespace kfloc::sensors

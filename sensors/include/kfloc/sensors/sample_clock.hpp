#pragma once
// Measurement instants of one sensor (thesis Table 2.3):
//   t[i+1] = t[i] + (dt + n_t),  n_t ~ N(0, sigma_t) drawn anew for every sample,
// with t[-1] = 0 (mission start), so t[0] = dt + n_t. The instants are kept as
// i * dt + (sum of the jitter draws), so the nominal period does not drift by rounding:
// the mean interval is dt exactly and only the jitter random walk remains.

#include <cstdint>

#include "kfloc/common/clock.hpp"
#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

class SampleClock {
 public:
  // period > 0, 0 <= jitter_sigma <= period / 10 (checked by the sensor configuration).
  SampleClock(double period, double jitter_sigma, std::uint64_t seed);

  // The next instant, seconds since mission start; strictly increasing.
  double next();
  // Index of the instant last returned (0 for the first), -1 before the first.
  std::int64_t index() const { return index_; }
  double period() const { return period_; }
  double jitter_sigma() const { return jitter_sigma_; }

 private:
  double period_;
  double jitter_sigma_;
  Rng rng_;
  std::int64_t index_ = -1;
  double jitter_sum_ = 0.0;
  double last_ = 0.0;
};

}  // namespace kfloc::sensors

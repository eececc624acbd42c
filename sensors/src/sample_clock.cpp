#include "kfloc/sensors/sample_clock.hpp"

#include <algorithm>

namespace kfloc::sensors {

SampleClock::SampleClock(double period, double jitter_sigma, std::uint64_t seed)
    : period_(period), jitter_sigma_(jitter_sigma), rng_(seed) {}

double SampleClock::next() {
  ++index_;
  jitter_sum_ += jitter_sigma_ * standard_normal(rng_);
  const double nominal = static_cast<double>(index_ + 1) * period_;
  // With sigma_t <= dt/10 a non-positive step is a 10-sigma event; the guard (1 us)
  // keeps the instants strictly increasing even then.
  last_ = std::max(nominal + jitter_sum_, last_ + 1e-6);
  return last_;
}

}  // namespace kfloc::sensors

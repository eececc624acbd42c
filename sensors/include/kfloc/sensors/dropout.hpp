#pragma once
// Dropouts: each sample instant is lost with a fixed probability (the sample is not
// published; its sequence number is skipped, so a gap in seq shows the dropout).

#include <cstdint>

#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

class Dropout {
 public:
  Dropout(double probability, std::uint64_t seed) : probability_(probability), rng_(seed) {}
  bool drop() { return uniform01(rng_) < probability_; }

 private:
  double probability_;
  Rng rng_;
};

}  // namespace kfloc::sensors

#pragma once
// The recent truth stream of one driver. The state at a measurement instant t_s is the
// LAST truth sample at t_j <= t_s propagated by the motion model for t_s - t_j (thesis
// Table 2.6), not the nearest sample: a sensor cannot know the future state.

#include <cstddef>
#include <deque>
#include <optional>

#include "kfloc/scenario/truth_state.hpp"

namespace kfloc::sensors {

class TruthBuffer {
 public:
  // max_gap: a sample older than this (s) before t_s is stale: no state (lost messages).
  explicit TruthBuffer(double max_gap = 0.05, std::size_t capacity = 64);

  // Stores a sample; false (not stored) when it is not newer than the last one.
  bool push(const scenario::TruthState& state);
  std::optional<scenario::TruthState> at(Utime t) const;

  bool empty() const { return samples_.empty(); }
  Utime latest() const { return samples_.back().utime; }

 private:
  Utime max_gap_;
  std::size_t capacity_;
  std::deque<scenario::TruthState> samples_;
};

}  // namespace kfloc::sensors

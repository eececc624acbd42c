#include "kfloc/sensors/truth_buffer.hpp"

#include <algorithm>

namespace kfloc::sensors {

TruthBuffer::TruthBuffer(double max_gap, std::size_t capacity)
    : max_gap_(to_utime(max_gap)), capacity_(std::max<std::size_t>(capacity, 2)) {}

bool TruthBuffer::push(const scenario::TruthState& state) {
  if (!samples_.empty() && state.utime <= samples_.back().utime) return false;
  samples_.push_back(state);
  if (samples_.size() > capacity_) samples_.pop_front();
  return true;
}

std::optional<scenario::TruthState> TruthBuffer::at(Utime t) const {
  // Last sample with utime <= t.
  const auto after = std::upper_bound(
      samples_.begin(), samples_.end(), t,
      [](Utime value, const scenario::TruthState& s) { return value < s.utime; });
  if (after == samples_.begin()) return std::nullopt;
  const scenario::TruthState& last = *std::prev(after);
  if (t - last.utime > max_gap_) return std::nullopt;
  scenario::TruthState s = scenario::propagate(last, to_seconds(t - last.utime));
  s.utime = t;
  return s;
}

}  // namespace kfloc::sensors

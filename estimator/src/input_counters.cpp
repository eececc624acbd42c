#include "kfloc/estimator/input_counters.hpp"

#include <spdlog/fmt/fmt.h>

namespace kfloc::estimator {

void InputCounters::dropped(int sensor, FuseResult why) {
  SensorCounts& s = of(sensor);
  switch (why) {
    case FuseResult::Late:
      ++s.late;
      ++totals_.late;
      break;
    case FuseResult::Future:
      ++s.future;
      ++totals_.future;
      break;
    case FuseResult::Duplicate:
      ++s.duplicate;
      ++totals_.duplicate;
      break;
    default:  // refused at the door: non-finite, or a time out of range
      invalid(sensor);
  }
}

void InputCounters::processed(const UpdateRecord& record) {
  SensorCounts& s = of(record.sensor);
  if (record.result == FuseResult::RejectedInvalid) {
    invalid(record.sensor);
  } else if (record.result == FuseResult::RejectedUnknownId) {
    ++s.unknown_id;
    ++totals_.unknown_id;
  } else if (record.result == FuseResult::RejectedNumeric) {
    ++s.numeric;
    ++totals_.numeric;
  } else if (record.result == FuseResult::Fused) {
    ++s.fused;
    ++totals_.fused;
  } else if (record.result == FuseResult::RejectedGate) {
    ++s.rejected_gate;
    ++totals_.rejected;
  }
}

std::string to_string(const TotalCounts& c) {
  return fmt::format(
      "received {} fused {} rejected {} late {} future {} duplicate {} invalid {} "
      "(out of range {}, malformed {}) unknown id {} numeric {}",
      c.received, c.fused, c.rejected, c.late, c.future, c.duplicate, c.invalid, c.out_of_range,
      c.malformed, c.unknown_id, c.numeric);
}

}  // namespace kfloc::estimator

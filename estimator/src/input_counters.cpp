#include "kfloc/estimator/input_counters.hpp"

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
  } else if (record.result == FuseResult::Fused) {
    ++s.fused;
    ++totals_.fused;
  } else if (record.result == FuseResult::RejectedGate) {
    ++s.rejected_gate;
    ++totals_.rejected;
  }
}

}  // namespace kfloc::estimator

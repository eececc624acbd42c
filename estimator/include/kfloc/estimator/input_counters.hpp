#pragma once
// Where every received message went, per configured sensor and in total: nothing is lost
// silently. The per-sensor counts are STATUS_<name>'s aiding_status_t fields; the totals go
// to the process's log lines.

#include <cstdint>
#include <string>
#include <vector>

#include "kfloc/estimator/fusion_records.hpp"

namespace kfloc::estimator {

// The reasons are distinct (docs/estimator-inputs.md): invalid input (of which out of range),
// late, future, duplicate, unknown beacon or landmark, numeric failure, the gate.
struct SensorCounts {
  std::int64_t received = 0, fused = 0, rejected_gate = 0, invalid = 0, late = 0, future = 0,
               duplicate = 0, out_of_range = 0, unknown_id = 0, numeric = 0;
};

struct TotalCounts {
  std::int64_t received = 0, malformed = 0, unknown_channel = 0, invalid = 0, late = 0,
               future = 0, duplicate = 0, out_of_range = 0, unknown_id = 0, numeric = 0,
               fused = 0, rejected = 0;
};

// One line for the process log: "received 10 fused 8 rejected 1 ...".
std::string to_string(const TotalCounts& c);

class InputCounters {
 public:
  explicit InputCounters(std::size_t sensors) : sensors_(sensors) {}

  // Any message on a subscribed channel, before it is matched to a sensor.
  void message() { ++totals_.received; }
  void unknown_channel() { ++totals_.unknown_channel; }
  // A range on a subscribed channel whose beacon id no configured sensor has.
  void unknown_beacon() { ++totals_.unknown_id; }
  // A message of `sensor` that decoded (a scan counts once, whatever it holds).
  void received(int sensor) { ++of(sensor).received; }
  // Bytes that are not a message of the sensor's type: invalid for the sensor.
  void malformed(int sensor) {
    ++totals_.malformed;
    ++of(sensor).invalid;
  }
  // Invalid input: non-finite, a time out of range, no fix.
  void invalid(int sensor) {
    ++of(sensor).invalid;
    ++totals_.invalid;
  }
  // Invalid with a reason of its own: finite, but outside the sensor's physical limits.
  void out_of_range(int sensor) {
    invalid(sensor);
    ++of(sensor).out_of_range;
    ++totals_.out_of_range;
  }
  // A measurement the engine did not take, by the engine's reason.
  void dropped(int sensor, FuseResult why);
  // A measurement the engine took: what the fuser made of it.
  void processed(const UpdateRecord& record);

  const SensorCounts& sensor(std::size_t i) const { return sensors_[i]; }
  const TotalCounts& totals() const { return totals_; }

 private:
  SensorCounts& of(int sensor) { return sensors_[static_cast<std::size_t>(sensor)]; }

  std::vector<SensorCounts> sensors_;
  TotalCounts totals_;
};

}  // namespace kfloc::estimator

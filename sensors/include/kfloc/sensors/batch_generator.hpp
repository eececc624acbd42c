#pragma once
// The whole sensor simulation in one process, without a network: the truth world steps
// as fast as the CPU allows, every sensor samples it (the same SensorSampler as the
// drivers) and all messages go into an lcm-log. Event timestamp = publication time on
// the simulated clock (us since mission start); the same scenario and seed give a
// byte-identical file.

#include <cstdint>
#include <map>
#include <string>

#include "kfloc/scenario/scenario.hpp"

namespace kfloc::sensors {

struct BatchResult {
  std::int64_t events = 0;
  std::map<std::string, std::int64_t> per_channel;
  std::int64_t truth_steps = 0;
};

// Writes the log of `scenario.duration` seconds to `path`; throws std::runtime_error
// when the file cannot be written. `cancelled` is polled once per simulated second.
BatchResult generate_batch_log(const scenario::Scenario& scenario, const std::string& path,
                               bool (*cancelled)() = nullptr);

}  // namespace kfloc::sensors

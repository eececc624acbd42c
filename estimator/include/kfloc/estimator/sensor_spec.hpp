#pragma once
// How a configured sensor feeds the estimator: its channel, kind, timing (for staleness)
// and the physical limits of its values, read the same way for every vehicle model.

#include <array>
#include <string>

#include "kfloc/common/config.hpp"
#include "kfloc/estimator/measurement.hpp"

namespace kfloc::estimator {

// Components of a kind's Measurement::z.
int dimension(SensorKind kind);

struct Limits {
  std::array<double, Measurement::kMaxDim> min{}, max{};
};
// Values no working sensor of the kind reports (per component of z).
Limits default_limits(SensorKind kind);

struct SensorSpec {
  std::string name;     // e.g. "range1"
  std::string channel;  // e.g. "SENSOR_RANGE1"
  SensorKind kind = SensorKind::Depth;
  int id = 0;                  // beacon id for ranges
  double period = 0.0;         // s, the sensor's nominal period (0: not given)
  double stale_timeout = 1.0;  // s without data before the sensor is reported stale
  Limits limits = default_limits(kind);
};

// channel, period, stale_periods / stale_timeout and limits {min, max} of the sensor
// entry `s` (the kind-specific keys are the model's to read).
SensorSpec read_sensor_spec(const Config& s, const std::string& name, SensorKind kind);

// Whether every component of m is inside the sensor's limits.
bool within_limits(const SensorSpec& spec, const Measurement& m);

}  // namespace kfloc::estimator

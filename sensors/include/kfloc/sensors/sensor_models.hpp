#pragma once
// The sensors layer's table of kinds: for each kind of the scenario's list
// (kfloc/scenario/sensor_kinds.hpp) its row, defined in sensors/src/kinds/<name>.cpp: the
// noise-free measurement from the true state (the clean model; every generic noise element
// then applies without code) and the sensor message a measurement is published as.

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <vector>

#include "kfloc/scenario/sensor_kinds.hpp"
#include "kfloc/scenario/truth_state.hpp"
#include "kfloc/sensors/measurement.hpp"
#include "kfloc/sensors/measurement_source.hpp"

namespace kfloc::sensors {

struct SensorKindModel {
  // The clean measurement at the true state `s` (anchor: the range's beacon, the USBL's
  // transceiver); nullptr for a kind that has a source of its own.
  Eigen::VectorXd (*clean)(const scenario::TruthState& s, const Eigen::Vector3d& anchor);
  // The bytes of the sensor message of `m` (dvl_t, ..., on SENSOR_<NAME>).
  std::vector<std::uint8_t> (*encode)(const Measurement& m);
  // A source of its own, for a kind that is not a clean model plus the noise channel (the
  // odometry measures over intervals, the LRF a varying number of landmarks); nullptr: the
  // clean model and the noise channel.
  std::unique_ptr<MeasurementSource> (*make_source)(const scenario::Scenario& scenario,
                                                    const scenario::SensorParams& params);
};

const SensorKindModel& kind_model(scenario::SensorKind kind);

namespace kinds {
#define KFLOC_SENSORS_KIND_MODEL(name) const SensorKindModel& name();
KFLOC_SCENARIO_SENSOR_KINDS(KFLOC_SENSORS_KIND_MODEL)
#undef KFLOC_SENSORS_KIND_MODEL
}  // namespace kinds

// For the encoders: a message of type T stamped with m's measurement time and sequence number.
template <typename T>
T stamped(const Measurement& m) {
  T msg;
  msg.utime = m.utime;
  msg.seq = m.seq;
  return msg;
}

// The clean measurement of a kind with a clean model (anchor: as SensorKindModel::clean).
Eigen::VectorXd clean_measurement(scenario::SensorKind kind, const scenario::TruthState& s,
                                  const Eigen::Vector3d& anchor);

// The NED offset from the transceiver of a USBL's (slant range, azimuth, elevation): the
// fix it publishes is the transceiver plus this (sensors/src/kinds/usbl.cpp).
Eigen::Vector3d usbl_offset(double range, double azimuth, double elevation);

}  // namespace kfloc::sensors

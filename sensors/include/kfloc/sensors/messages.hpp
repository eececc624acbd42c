#pragma once
// The drivers' side of the channel contract (docs/sensors.md): SENSOR_<NAME> (dvl_t, ahrs_t,
// depth_t, range_t, usbl_t, wheel_odometry_t, lrf_scan_t) and SIM_NOISE_<NAME>
// (sensor_noise_t), NAME = DVL, AHRS, DEPTH, RANGE1..., USBL, ODOMETRY, LRF. The
// simulator's SIM_TRUTH and SIM_SCENARIO are in kfloc/scenario/truth_messages.hpp.

#include <cstdint>
#include <string>
#include <vector>

#include "kfloc/scenario/truth_messages.hpp"
#include "kfloc/sensors/sensor_sampler.hpp"

namespace kfloc::sensors {

std::string sensor_channel(const std::string& sensor_name);  // SENSOR_RANGE1
std::string noise_channel(const std::string& sensor_name);   // SIM_NOISE_RANGE1

struct EncodedMessage {
  std::string channel;
  std::vector<std::uint8_t> bytes;
};

// The sensor message (dvl_t, ahrs_t, depth_t, range_t, usbl_t, wheel_odometry_t, lrf_scan_t).
EncodedMessage encode_measurement(const Measurement& m);
// The sensor_noise_t annotation of a measurement (same utime and seq).
EncodedMessage encode_noise(const Measurement& m);

}  // namespace kfloc::sensors

#pragma once
// The LCM side of the sensor simulation: channel names and conversions between the
// library's types and the kfloc LCM messages. Channel contract (docs/sensors.md):
//   SIM_TRUTH (truth_t), SIM_SCENARIO (scenario_t), SENSOR_<NAME> (dvl_t, ahrs_t,
//   depth_t, range_t, wheel_odometry_t, lrf_scan_t), SIM_NOISE_<NAME> (sensor_noise_t),
//   NAME = DVL, AHRS, DEPTH, RANGE1..., ODOMETRY, LRF

#include <cstdint>
#include <string>
#include <vector>

#include "kfloc/scenario_t.hpp"
#include "kfloc/sensors/scenario.hpp"
#include "kfloc/sensors/sensor_sampler.hpp"
#include "kfloc/truth_t.hpp"

namespace kfloc::sensors {

inline const std::string kTruthChannel = "SIM_TRUTH";
inline const std::string kScenarioChannel = "SIM_SCENARIO";
std::string sensor_channel(const std::string& sensor_name);  // SENSOR_RANGE1
std::string noise_channel(const std::string& sensor_name);   // SIM_NOISE_RANGE1

truth_t to_message(const sim::TruthState& s, const std::string& vehicle = "underwater");
// False when the message does not describe a usable state (non-finite values).
bool from_message(const truth_t& msg, sim::TruthState& out);

scenario_t scenario_message(const Scenario& scenario, Utime utime,
                            const std::string& resolved);

struct EncodedMessage {
  std::string channel;
  std::vector<std::uint8_t> bytes;
};

// The sensor message (dvl_t, ahrs_t, depth_t, range_t, wheel_odometry_t, lrf_scan_t).
EncodedMessage encode_measurement(const Measurement& m);
// The sensor_noise_t annotation of a measurement (same utime and seq).
EncodedMessage encode_noise(const Measurement& m);

template <typename T>
std::vector<std::uint8_t> encode(const T& msg) {
  std::vector<std::uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

}  // namespace kfloc::sensors

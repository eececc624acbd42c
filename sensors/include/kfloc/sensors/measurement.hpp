#pragma once
// One measurement of a simulated sensor with what was injected into it: the value the
// driver publishes (noise.measured) beside the noise-free value (clean) at its instant.
// For the LRF the vectors hold (range, bearing) pairs, one per observation; for the
// odometry (left, right) wheel travel over `interval`; for the USBL (slant range, azimuth,
// elevation) of the vehicle seen from `anchor`, published as the position they give.

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "kfloc/common/clock.hpp"
#include "kfloc/scenario/sensor_params.hpp"
#include "kfloc/sensors/noise_channel.hpp"

namespace kfloc::sensors {

// What became of a sample instant. Every instant is annotated (SIM_NOISE_<NAME>), so that
// verification tells a designed dropout and a missed truth apart from transport loss.
enum class SampleOutcome : std::uint8_t {
  Measured,  // published
  Dropout,   // a designed dropout: not published
  NoTruth,   // no truth state at the instant (missed SIM_TRUTH): not published
};

struct Measurement {
  const scenario::SensorParams* params = nullptr;
  SampleOutcome outcome = SampleOutcome::Measured;
  std::int64_t seq = 0;     // index of the sample instant
  Utime utime = 0;          // measurement time (the jittered instant), us
  double latency = 0.0;     // s: constant + time of flight
  Utime publish_utime = 0;  // utime + latency, us
  Eigen::VectorXd clean;    // LRF: NaN pairs for false detections (there is no true value)
  NoiseDraw noise;
  std::vector<int> landmark_ids;  // LRF: per observation, -1 = unknown / false detection
  double interval = 0.0;          // odometry: seconds covered by the wheel travel
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // USBL: the transceiver it measures from
};

}  // namespace kfloc::sensors

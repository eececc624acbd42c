#pragma once
// A sensor message's bytes -> the measurements it carries, through the decode function of
// the sensor's kind (its row of the table of kinds, src/kinds/<name>.cpp). Decoding only:
// what is then accepted, counted or fused is the node's business. Nothing here trusts the
// sender: bytes that do not decode exactly as the kind's message type are Malformed.

#include <vector>

#include "kfloc/estimator/measurement.hpp"
#include "kfloc/estimator/sensor_spec.hpp"

namespace kfloc::estimator {

enum class Decoded : std::uint8_t {
  Ok,           // `parts` holds the measurements
  OtherSensor,  // a valid message of another sensor on the same channel (a beacon's id)
  Malformed,    // the bytes are not a message of the sensor's type
  NoFix,        // the sensor says its value is not valid (DVL without bottom lock)
};

struct DecodedMessage {
  Decoded outcome = Decoded::Malformed;
  // The message's own utime and seq (Ok and NoFix): what identifies it in a log.
  Utime utime = 0;
  std::int64_t seq = 0;
  // Kind-specific sanity of the message beyond the per-component limits (the odometry
  // interval): false makes every part out of range.
  bool plausible = true;
  // One measurement, or one per observation of a scan (Measurement::part numbers them).
  // Reused from message to message: steady-state decoding allocates nothing, except for an
  // LRF scan, whose observations LCM decodes into a vector of their own.
  std::vector<Measurement> parts;
};

// Longest odometry interval a message may claim, s.
inline constexpr double kMaxOdometryInterval = 10.0;

// Decodes `data` as a message of the sensor `spec` (index `sensor` in the configuration),
// received at `arrival`, into `out`.
void decode_message(const SensorSpec& spec, int sensor, const void* data, int size,
                    Utime arrival, DecodedMessage& out);

}  // namespace kfloc::estimator

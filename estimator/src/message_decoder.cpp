#include "kfloc/estimator/message_decoder.hpp"

#include "kfloc/ahrs_t.hpp"
#include "kfloc/depth_t.hpp"
#include "kfloc/dvl_t.hpp"
#include "kfloc/lrf_scan_t.hpp"
#include "kfloc/range_t.hpp"
#include "kfloc/usbl_t.hpp"
#include "kfloc/wheel_odometry_t.hpp"

namespace kfloc::estimator {
namespace {

template <typename T>
bool decode_exact(const void* data, int size, T& msg) {
  return msg.decode(data, 0, size) == size;
}

// Each takes the message's header fields into `m` (sensor, kind, dim and arrival are set)
// and adds its measurements to out.parts.
using DecodeFn = Decoded (*)(const SensorSpec&, const void*, int, Measurement&, DecodedMessage&);

Decoded decode_ahrs(const SensorSpec&, const void* data, int size, Measurement& m,
                    DecodedMessage& out) {
  ahrs_t msg{};
  if (!decode_exact(data, size, msg)) return Decoded::Malformed;
  m.utime = msg.utime;
  m.seq = msg.seq;
  for (std::size_t k = 0; k < 3; ++k) {
    m.z[AttitudeZ::roll + k] = msg.attitude[k];
    m.z[AttitudeZ::p + k] = msg.angular_rate[k];
  }
  out.parts.push_back(m);
  return Decoded::Ok;
}

Decoded decode_dvl(const SensorSpec&, const void* data, int size, Measurement& m,
                   DecodedMessage& out) {
  dvl_t msg{};
  if (!decode_exact(data, size, msg)) return Decoded::Malformed;
  m.utime = msg.utime;
  m.seq = msg.seq;
  if (!msg.bottom_lock) return Decoded::NoFix;  // no valid velocity without bottom lock
  for (std::size_t k = 0; k < 3; ++k) m.z[VelocityZ::u + k] = msg.velocity[k];
  out.parts.push_back(m);
  return Decoded::Ok;
}

Decoded decode_depth(const SensorSpec&, const void* data, int size, Measurement& m,
                     DecodedMessage& out) {
  depth_t msg{};
  if (!decode_exact(data, size, msg)) return Decoded::Malformed;
  m.utime = msg.utime;
  m.seq = msg.seq;
  m.z[DepthZ::depth] = msg.depth;
  out.parts.push_back(m);
  return Decoded::Ok;
}

// All beacons may share one channel: a range of another beacon is not this sensor's.
Decoded decode_range(const SensorSpec& spec, const void* data, int size, Measurement& m,
                     DecodedMessage& out) {
  range_t msg{};
  if (!decode_exact(data, size, msg)) return Decoded::Malformed;
  if (msg.beacon_id != spec.id) return Decoded::OtherSensor;
  m.utime = msg.utime;
  m.seq = msg.seq;
  m.id = msg.beacon_id;
  m.z[RangeZ::range] = msg.range;
  out.parts.push_back(m);
  return Decoded::Ok;
}

Decoded decode_usbl(const SensorSpec&, const void* data, int size, Measurement& m,
                    DecodedMessage& out) {
  usbl_t msg{};
  if (!decode_exact(data, size, msg)) return Decoded::Malformed;
  m.utime = msg.utime;
  m.seq = msg.seq;
  for (std::size_t k = 0; k < 3; ++k) {
    m.z[UsblZ::n + k] = msg.position[k];
    m.z[UsblZ::transceiver_n + k] = msg.transceiver[k];
  }
  out.parts.push_back(m);
  return Decoded::Ok;
}

// aux = the interval dt (s).
Decoded decode_odometry(const SensorSpec&, const void* data, int size, Measurement& m,
                        DecodedMessage& out) {
  wheel_odometry_t msg{};
  if (!decode_exact(data, size, msg)) return Decoded::Malformed;
  m.utime = msg.utime;
  m.seq = msg.seq;
  m.z[OdometryZ::velocity] = msg.velocity;
  m.z[OdometryZ::yaw_rate] = msg.yaw_rate;
  m.z[OdometryZ::delta_left] = msg.delta_left;
  m.z[OdometryZ::delta_right] = msg.delta_right;
  m.aux = msg.dt;
  out.plausible = msg.dt >= 0.0 && msg.dt <= kMaxOdometryInterval;
  out.parts.push_back(m);
  return Decoded::Ok;
}

// One measurement per observation, id = landmark id (-1: unknown).
// The observation count comes from the sender: before LCM allocates that many, it must fit
// the bytes (fingerprint 8, utime 8, seq 8, count 4, then 4 + 8 + 8 per observation), or a
// 28-byte message could claim a gigabyte.
bool lrf_count_fits(const void* data, int size) {
  constexpr int kHeader = 28, kObservation = 20;
  if (size < kHeader) return false;
  const auto* b = static_cast<const unsigned char*>(data);
  const std::int32_t n = static_cast<std::int32_t>((std::uint32_t{b[24]} << 24) |
                                                   (std::uint32_t{b[25]} << 16) |
                                                   (std::uint32_t{b[26]} << 8) | b[27]);
  return n >= 0 && n <= (size - kHeader) / kObservation;
}

Decoded decode_lrf(const SensorSpec&, const void* data, int size, Measurement& m,
                   DecodedMessage& out) {
  lrf_scan_t msg{};
  if (!lrf_count_fits(data, size) || !decode_exact(data, size, msg)) return Decoded::Malformed;
  m.utime = msg.utime;
  m.seq = msg.seq;
  int part = 0;
  for (const auto& obs : msg.observations) {
    Measurement& o = out.parts.emplace_back(m);
    o.id = obs.landmark_id;
    o.part = part++;
    o.z[LandmarkZ::range] = obs.range;
    o.z[LandmarkZ::bearing] = obs.bearing;
  }
  return Decoded::Ok;
}

DecodeFn decoder_of(SensorKind kind) {
  switch (kind) {
    case SensorKind::Attitude: return decode_ahrs;
    case SensorKind::Velocity: return decode_dvl;
    case SensorKind::Depth: return decode_depth;
    case SensorKind::Range: return decode_range;
    case SensorKind::Usbl: return decode_usbl;
    case SensorKind::Odometry: return decode_odometry;
    case SensorKind::Landmark: return decode_lrf;
  }
  return nullptr;
}

}  // namespace

void decode_message(const SensorSpec& spec, int sensor, const void* data, int size,
                    Utime arrival, DecodedMessage& out) {
  out.parts.clear();
  out.plausible = true;
  Measurement m;
  m.sensor = sensor;
  m.kind = spec.kind;
  m.arrival = arrival;
  m.dim = dimension(spec.kind);
  const DecodeFn decode = decoder_of(spec.kind);
  out.outcome = decode != nullptr ? decode(spec, data, size, m, out) : Decoded::Malformed;
  out.utime = m.utime;
  out.seq = m.seq;
  if (out.outcome != Decoded::Ok) out.parts.clear();
}

}  // namespace kfloc::estimator

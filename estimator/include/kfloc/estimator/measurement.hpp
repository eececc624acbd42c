#pragma once
// A measurement as the fusion engine sees it: decoded from its message, stamped with its
// measurement time, small and fixed-size so that queueing it allocates nothing.

#include <array>
#include <cmath>
#include <cstdint>

#include "kfloc/common/clock.hpp"
#include "kfloc/estimator/sensor_kind.hpp"

namespace kfloc::estimator {

struct Measurement {
  static constexpr int kMaxDim = 6;

  Utime utime = 0;          // measurement time, us
  Utime arrival = 0;        // arrival order key (wall us live, log timestamp in replay)
  std::int64_t order = 0;   // arrival sequence number: breaks ties of equal utime stably
  std::int64_t seq = 0;     // the message's sequence number (duplicates share it)
  int part = 0;             // index within its message (an LRF scan's observations)
  int sensor = -1;          // index of the sensor in the estimator's configuration
  SensorKind kind = SensorKind::Depth;
  int id = 0;               // beacon or landmark id
  int dim = 0;              // used entries of z
  std::array<double, kMaxDim> z{};
  double aux = 0.0;         // kind-specific extra (odometry: interval dt, s)

  bool finite() const {
    for (int i = 0; i < dim; ++i) {
      if (!std::isfinite(z[static_cast<std::size_t>(i)])) return false;
    }
    return std::isfinite(aux) && dim >= 0 && dim <= kMaxDim;
  }
};

// What makes two deliveries the same measurement: a copy of a message carries the same
// sensor, measurement time and sequence number (a restarted driver counts seq from 0
// again, but at other times).
struct MeasurementKey {
  Utime utime = 0;
  std::int64_t seq = 0;
  int sensor = -1;
  int part = 0;

  static MeasurementKey of(const Measurement& m) { return {m.utime, m.seq, m.sensor, m.part}; }
  bool same_as(const Measurement& m) const {
    return utime == m.utime && seq == m.seq && sensor == m.sensor && part == m.part;
  }
};

}  // namespace kfloc::estimator

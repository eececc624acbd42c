#include "kfloc/estimator/sensor_spec.hpp"

#include <cmath>

namespace kfloc::estimator {

const char* to_string(SensorKind kind) {
  switch (kind) {
    case SensorKind::Attitude: return "attitude";
    case SensorKind::Velocity: return "velocity";
    case SensorKind::Depth: return "depth";
    case SensorKind::Range: return "range";
    case SensorKind::Usbl: return "usbl";
    case SensorKind::Odometry: return "odometry";
    case SensorKind::Landmark: return "landmark";
  }
  return "unknown";
}

int dimension(SensorKind kind) {
  switch (kind) {
    case SensorKind::Attitude: return 6;
    case SensorKind::Velocity: return 3;
    case SensorKind::Depth: return 1;
    case SensorKind::Range: return 1;
    case SensorKind::Usbl: return 6;
    case SensorKind::Odometry: return 4;
    case SensorKind::Landmark: return 2;
  }
  return 0;
}

// What no working sensor of the kind reports: far outside any vehicle's envelope, so only
// corrupt values fall outside. Overridable per sensor with `limits: {min, max}`.
Limits default_limits(SensorKind kind) {
  constexpr double pi = M_PI;
  const double eps = 1e-9;
  switch (kind) {
    case SensorKind::Attitude:  // roll, pitch, yaw (rad), body rates p, q, r (rad/s)
      return {{-pi - eps, -pi / 2 - eps, -2 * pi, -35.0, -35.0, -35.0},
              {pi + eps, pi / 2 + eps, 2 * pi, 35.0, 35.0, 35.0}};
    case SensorKind::Velocity:  // u, v, w (m/s): DVLs track to about 9 m/s
      return {{-10.0, -10.0, -10.0}, {10.0, 10.0, 10.0}};
    case SensorKind::Depth:  // m, positive down; a little above the surface is noise
      return {{-20.0}, {11000.0}};
    case SensorKind::Range:  // m: acoustic ranges reach about 7 km
      return {{0.0}, {10000.0}};
    case SensorKind::Usbl:  // m: fix and transceiver, NED, inside 100 km (an acoustic link's reach)
      return {{-1e5, -1e5, -1e5, -1e5, -1e5, -1e5}, {1e5, 1e5, 1e5, 1e5, 1e5, 1e5}};
    case SensorKind::Odometry:  // velocity (m/s), yaw rate (rad/s), wheel travel (m)
      return {{-10.0, -20.0, -10.0, -10.0}, {10.0, 20.0, 10.0, 10.0}};
    case SensorKind::Landmark:  // range (m), bearing (rad)
      return {{0.0, -2 * pi}, {500.0, 2 * pi}};
  }
  return {};
}

SensorSpec read_sensor_spec(const Config& s, const std::string& name, SensorKind kind) {
  SensorSpec spec;
  spec.name = name;
  spec.kind = kind;
  spec.channel = s.get<std::string>("channel");
  spec.period = s.get_nonnegative("period", 0.0);
  if (spec.period > 3600.0) s.fail("period", "must be <= 3600 s");
  const double stale_periods = s.get_positive("stale_periods", 3.0);
  // Three periods plus the scheduling slack of a loaded computer; 1 s when the period is
  // not given.
  const double stale_default = spec.period > 0.0 ? stale_periods * spec.period + 0.05 : 1.0;
  spec.stale_timeout = s.get_positive("stale_timeout", stale_default);
  if (spec.stale_timeout > 3600.0) s.fail("stale_timeout", "must be <= 3600 s");
  spec.limits = default_limits(kind);
  if (const auto limits = s.optional_child("limits")) {
    const int n = dimension(kind);
    for (const char* key : {"min", "max"}) {
      if (!limits->has(key)) continue;
      const Eigen::VectorXd v = limits->get_vector(key, n);
      auto& out = std::string(key) == "min" ? spec.limits.min : spec.limits.max;
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(v[i])) limits->fail(key, "must be finite numbers");
        out[static_cast<std::size_t>(i)] = v[i];
      }
    }
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!(spec.limits.min[k] < spec.limits.max[k])) {
        limits->fail("max", "must be above min in every component");
      }
    }
  }
  return spec;
}

bool within_limits(const SensorSpec& spec, const Measurement& m) {
  for (int i = 0; i < m.dim; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!(m.z[k] >= spec.limits.min[k] && m.z[k] <= spec.limits.max[k])) return false;
  }
  return true;
}

}  // namespace kfloc::estimator

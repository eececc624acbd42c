#pragma once
// A small seeded underwater data set for the estimator tests: a vehicle at 1 m/s on a
// circle at constant depth, four beacons, and the measurements the drivers would send
// (AHRS 100 Hz, DVL 5 Hz, depth 50 Hz, ranges 10 Hz each), exact times, Gaussian noise,
// optionally outliers and an error common to every range (a sound-speed error).
// Not the sensor simulation (sensors/): only enough to exercise the fusion.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/estimator/measurement.hpp"

namespace kfloc::estimator::testing {

struct TruthPoint {
  Utime utime;
  Eigen::Vector3d position;
};

struct Dataset {
  std::vector<Measurement> measurements;  // in time order
  std::vector<TruthPoint> truth;          // at every AHRS instant
};

inline const char* kScenario = R"(
beacons:
  - {id: 1, position: [-60.0, -60.0, 30.0]}
  - {id: 2, position: [60.0, -60.0, 32.0]}
  - {id: 3, position: [60.0, 60.0, 28.0]}
  - {id: 4, position: [-60.0, 60.0, 35.0]}
estimator:
  model: underwater
  lag: 0.3
  gate_probability: 0.999
  process: {acceleration_noise: [0.05, 0.05, 0.02]}
  ukf: {alpha: 0.5, beta: 2.0, kappa: 0.0}
  sensors:
    ahrs: {channel: SENSOR_AHRS, type: attitude}
    dvl: {channel: SENSOR_DVL, type: velocity, noise: {covariance: [0.1, 0.1, 0.1]}}
    depth: {channel: SENSOR_DEPTH, type: depth, noise: {covariance: [0.2]}}
    range1: {channel: SENSOR_RANGE1, type: range, beacon: 1, noise: {covariance: [0.1]}}
    range2: {channel: SENSOR_RANGE2, type: range, beacon: 2, noise: {covariance: [0.1]}}
    range3: {channel: SENSOR_RANGE3, type: range, beacon: 3, noise: {covariance: [0.1]}}
    range4: {channel: SENSOR_RANGE4, type: range, beacon: 4, noise: {covariance: [0.1]}}
)";

// kScenario with the 11-state model: a slowly varying range error common to every beacon
// (sigma 0.5 m, tau 100 s), small DVL and depth errors.
inline std::string scenario_with_sensor_errors() {
  std::string s = kScenario;
  const std::string before = "  sensors:\n";
  s.replace(s.find(before), before.size(),
            "  sensor_errors:\n"
            "    dvl: {sigma: [0.01, 0.01, 0.01], tau: 1.0}\n"
            "    depth: {sigma: 0.02, tau: 1.0}\n"
            "    range: {sigma: 0.5, tau: 100.0}\n" +
                before);
  return s;
}

// Sensor indices follow the order of `estimator.sensors` above.
enum : int { kAhrs = 0, kDvl = 1, kDepth = 2, kRange1 = 3 };

inline Dataset make_dataset(double duration_s, unsigned seed, double outlier_probability = 0.0,
                            double common_range_error = 0.0) {
  const Eigen::Vector3d beacons[4] = {{-60, -60, 30}, {60, -60, 32}, {60, 60, 28}, {-60, 60, 35}};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Dataset d;
  const double radius = 40.0, speed = 1.0, depth = 10.0;
  const double omega = speed / radius;
  auto position = [&](double t) {
    return Eigen::Vector3d(radius * std::cos(omega * t), radius * std::sin(omega * t), depth);
  };
  auto yaw = [&](double t) { return std::atan2(std::cos(omega * t), -std::sin(omega * t)); };
  const Utime end = to_utime(duration_s);
  for (Utime t = 0; t <= end; t += 10000) {  // 100 Hz: the AHRS drives the sample grid
    const double ts = to_seconds(t);
    d.truth.push_back({t, position(ts)});
    Measurement att;
    att.utime = t;
    att.sensor = kAhrs;
    att.kind = SensorKind::Attitude;
    att.dim = 6;
    att.z = {0.0, 0.0, yaw(ts), 0.0, 0.0, omega};
    d.measurements.push_back(att);
    if (t % 20000 == 0) {
      Measurement m;
      m.utime = t;
      m.sensor = kDepth;
      m.kind = SensorKind::Depth;
      m.dim = 1;
      m.z[0] = depth + 0.2 * unit(rng);
      d.measurements.push_back(m);
    }
    if (t % 200000 == 0) {
      Measurement m;
      m.utime = t;
      m.sensor = kDvl;
      m.kind = SensorKind::Velocity;
      m.dim = 3;
      m.z = {speed + 0.1 * unit(rng), 0.1 * unit(rng), 0.1 * unit(rng), 0, 0, 0};
      d.measurements.push_back(m);
    }
    if (t % 100000 == 0) {
      for (int k = 0; k < 4; ++k) {
        Measurement m;
        m.utime = t;
        m.sensor = kRange1 + k;
        m.kind = SensorKind::Range;
        m.id = k + 1;
        m.dim = 1;
        m.z[0] = (position(ts) - beacons[k]).norm() + common_range_error + 0.1 * unit(rng);
        if (uniform(rng) < outlier_probability) m.z[0] += 5.0 + 20.0 * uniform(rng);
        d.measurements.push_back(m);
      }
    }
  }
  return d;
}

inline Eigen::Vector3d truth_at(const Dataset& d, Utime t) {
  const auto index = static_cast<std::size_t>(t / 10000);
  return d.truth[std::min(index, d.truth.size() - 1)].position;
}

}  // namespace kfloc::estimator::testing

#pragma once
// A small seeded indoor data set for the estimator tests: a differential-drive robot on a
// wavy loop among twelve landmarks, wheel odometry at 50 Hz (wheel noise Var = k^2 |d|,
// correlated between the wheels, exactly the estimator's motion model) and LRF scans at 5 Hz
// offset by 10 ms from the odometry grid (so landmark updates fall inside odometry intervals),
// range-bearing noise sigma_r = 0.02 + 0.01 d, sigma_b = 0.5 deg, correlation 0.3, 270 deg
// field of view, 15 m range, optional false detections and dropped odometry messages.
// Not the sensor simulation (sensors/): only enough to exercise the fusion.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include "kfloc/estimator/measurement.hpp"

namespace kfloc::estimator::testing {

struct IndoorOptions {
  bool known_ids = true;            // observations carry the landmark id (else -1)
  double false_rate = 0.0;          // false detections per scan (Poisson), id -1
  double odometry_drop = 0.0;       // probability that an odometry message is lost
  double outage_from = -1.0;        // s: no odometry message in [outage_from, outage_to)
  double outage_to = -1.0;
  bool noise = true;                // false: noise-free odometry and LRF
  // Kidnapping: at kidnap_at s the pose jumps by (dx, dy, dtheta); the odometry does not
  // see it (the wheel travel is that of the motion before and after).
  double kidnap_at = -1.0;
  double kidnap_dx = 0.0, kidnap_dy = 0.0, kidnap_dtheta = 0.0;
};

struct IndoorPose {
  double x, y, theta;
};

struct IndoorDataset {
  std::vector<Measurement> measurements;  // in time order
  std::vector<IndoorPose> truth;          // every millisecond from t = 0
  int false_detections = 0;
  int observations = 0;                   // true landmark observations
};

inline const char* kIndoorScenario = R"(
world:
  landmarks:
    - {id: 1, position: [3.0, 2.0]}
    - {id: 2, position: [15.0, 0.5]}
    - {id: 3, position: [27.0, 2.5]}
    - {id: 4, position: [29.0, 10.0]}
    - {id: 5, position: [26.0, 18.0]}
    - {id: 6, position: [15.0, 19.5]}
    - {id: 7, position: [4.0, 17.5]}
    - {id: 8, position: [1.0, 10.0]}
    - {id: 9, position: [11.0, 8.0]}
    - {id: 10, position: [19.0, 12.0]}
    - {id: 11, position: [15.0, 14.0]}
    - {id: 12, position: [14.0, 6.0]}
estimator:
  model: indoor
  lag: 0.1
  gate_probability: 0.999
  association: ASSOCIATION
  process: {track: 0.5, wheel_sigma: 0.01, wheel_correlation: 0.3}
  initial: {position: [23.0, 10.0], heading: 1.5707963267948966, covariance: [0.1, 0.1, 0.02]}
  ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
  sensors:
    odometry: {channel: SENSOR_ODOMETRY, type: odometry}
    lrf:
      channel: SENSOR_LRF
      type: landmark
      noise: {covariance: [[0.0004, 5.236e-05], [5.236e-05, 7.6154e-05]], form: linear,
              slope: [0.01, 0.0]}
)";

// The scenario text with `association: id | nearest`.
inline std::string indoor_scenario(const std::string& association) {
  std::string s = kIndoorScenario;
  s.replace(s.find("ASSOCIATION"), 11, association);
  return s;
}

inline const char* kRelocalisation = R"(
  relocalisation:
    enabled: true
    loss: {min_observations: 3, min_fused_fraction: 0.5, scans: 5}
    confirm_scans: 3
    keep_distance: 0.5
    keep_angle_deg: 5.0
    max_hypotheses: 2000
    min_inliers: 4
    min_inlier_fraction: 0.5
    margin: 1
    min_baseline: 1.0
    pair_tolerance: 0.3
    inlier_distance: 0.3
    inlier_slope: 0.05
    distinct_distance: 1.0
    distinct_angle_deg: 17.0
    covariance_inflation: 4.0
    min_position_sigma: 0.05
    min_heading_sigma_deg: 1.0
)";

// The synthetic scenario with the relocalisation section of config/indoor.yaml (and, with
// global_start, no initial pose: `initial: unknown`).
inline std::string indoor_scenario_with_relocalisation(const std::string& association,
                                                       bool global_start = false) {
  std::string s = indoor_scenario(association);
  const std::string ukf = "  ukf: {alpha";
  s.insert(s.find(ukf), std::string(kRelocalisation).substr(1));
  if (global_start) {
    const auto at = s.find("  initial: {");
    s.replace(at, s.find('\n', at) - at, "  initial: unknown");
  }
  return s;
}

enum : int { kOdometry = 0, kLrf = 1 };

inline IndoorDataset make_indoor_dataset(double duration_s, unsigned seed,
                                         const IndoorOptions& opt = {}) {
  const double lm[12][2] = {{3, 2},  {15, 0.5}, {27, 2.5}, {29, 10}, {26, 18}, {15, 19.5},
                            {4, 17.5}, {1, 10},  {11, 8},   {19, 12}, {15, 14}, {14, 6}};
  const double track = 0.5, k = 0.01, rho_w = 0.3;
  const double pi = 3.14159265358979323846;
  const double sb = 0.5 * pi / 180.0, rho_z = 0.3, fov = 1.5 * pi, max_range = 15.0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double scale = opt.noise ? 1.0 : 0.0;

  IndoorDataset d;
  // Truth: speed 0.8 m/s, yaw rate 0.1 + 0.15 sin(2 pi t / 20) (a loop of radius ~8 m with
  // weaving), integrated exactly per millisecond (constant rates over each ms).
  IndoorPose p{23.0, 10.0, pi / 2};
  const Utime end = to_utime(duration_s);
  d.truth.push_back(p);
  double dl = 0.0, dr = 0.0;  // true wheel travel since the last odometry sample
  Utime last_odometry = 0;
  for (Utime t = 1000; t <= end; t += 1000) {
    const double ts = to_seconds(t) - 0.0005;
    const double v = 0.8, w = 0.1 + 0.15 * std::sin(2.0 * pi * ts / 20.0);
    const double ds = v * 0.001, dth = w * 0.001;
    const double a = dth, chord = std::abs(a) < 1e-9 ? ds : ds * std::sin(a / 2) / (a / 2);
    p.x += chord * std::cos(p.theta + a / 2);
    p.y += chord * std::sin(p.theta + a / 2);
    p.theta = std::remainder(p.theta + a, 2.0 * pi);
    if (opt.kidnap_at >= 0.0 && t == to_utime(opt.kidnap_at)) {
      p.x += opt.kidnap_dx;
      p.y += opt.kidnap_dy;
      p.theta = std::remainder(p.theta + opt.kidnap_dtheta, 2.0 * pi);
    }
    d.truth.push_back(p);
    dl += ds - 0.5 * track * dth;
    dr += ds + 0.5 * track * dth;
    if (t % 20000 == 0) {
      // Correlated wheel noise, Var = k^2 |d| per wheel.
      const double sl = k * std::sqrt(std::abs(dl)), sr = k * std::sqrt(std::abs(dr));
      const double e1 = unit(rng), e2 = unit(rng);
      const double nl = scale * sl * e1;
      const double nr = scale * sr * (rho_w * e1 + std::sqrt(1.0 - rho_w * rho_w) * e2);
      const double dt = to_seconds(t - last_odometry);
      Measurement m;
      m.utime = t;
      m.sensor = kOdometry;
      m.kind = SensorKind::Odometry;
      m.dim = 4;
      const double ml = dl + nl, mr = dr + nr;
      m.z = {(ml + mr) / (2 * dt), (mr - ml) / (track * dt), ml, mr, 0.0, 0.0};
      m.aux = dt;
      const bool outage = to_seconds(t) >= opt.outage_from && to_seconds(t) < opt.outage_to;
      if (uniform(rng) >= opt.odometry_drop && !outage) {
        d.measurements.push_back(m);
      }
      // A lost message loses its travel (what an estimator sees from a dropping driver).
      dl = dr = 0.0;
      last_odometry = t;
    }
    if (t % 200000 == 10000) {  // LRF, 10 ms after an odometry sample
      int part = 0;  // observations of one scan, as the estimator node numbers them
      for (int j = 0; j < 12; ++j) {
        const double dx = lm[j][0] - p.x, dy = lm[j][1] - p.y;
        const double r = std::hypot(dx, dy);
        const double b = std::remainder(std::atan2(dy, dx) - p.theta, 2.0 * pi);
        if (r > max_range || std::abs(b) > fov / 2) continue;
        const double sr = 0.02 + 0.01 * r;
        const double e1 = unit(rng), e2 = unit(rng);
        Measurement m;
        m.utime = t;
        m.sensor = kLrf;
        m.kind = SensorKind::Landmark;
        m.id = opt.known_ids ? j + 1 : -1;
        m.part = part++;
        m.dim = 2;
        m.z[0] = r + scale * sr * e1;
        m.z[1] = std::remainder(
            b + scale * sb * (rho_z * e1 + std::sqrt(1.0 - rho_z * rho_z) * e2), 2.0 * pi);
        d.measurements.push_back(m);
        ++d.observations;
      }
      std::poisson_distribution<int> count(opt.false_rate > 0 ? opt.false_rate : 1e-12);
      const int n = opt.false_rate > 0 ? count(rng) : 0;
      for (int i = 0; i < n; ++i) {
        Measurement m;
        m.utime = t;
        m.sensor = kLrf;
        m.kind = SensorKind::Landmark;
        m.id = -1;
        m.part = part++;
        m.dim = 2;
        m.z[0] = 0.5 + (max_range - 0.5) * uniform(rng);
        m.z[1] = fov * (uniform(rng) - 0.5);
        d.measurements.push_back(m);
        ++d.false_detections;
      }
    }
  }
  return d;
}

inline IndoorPose indoor_truth_at(const IndoorDataset& d, Utime t) {
  const auto index = static_cast<std::size_t>(t / 1000);
  return d.truth[std::min(index, d.truth.size() - 1)];
}

}  // namespace kfloc::estimator::testing

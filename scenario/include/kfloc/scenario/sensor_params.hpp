#pragma once
// Everything that describes one simulated sensor: timing, latency and every noise
// element. Read from YAML (a preset, then the scenario's overrides on top) and written
// back complete into the resolved scenario, so a log describes its own sensors.
// Keys and units: docs/sensors.md.

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/scenario/sensor_kinds.hpp"

namespace kfloc::scenario {

// The kind's row of the table of kinds (sensor_kinds.hpp), as strings and vectors.
std::string kind_name(SensorKind kind);  // "dvl", "ahrs", ...
// True for the sensors of the indoor robot (odometry, lrf).
bool is_indoor(SensorKind kind);
// The kind of a sensor name: a kind's name, or a numbered kind's name and a number >= 1
// (range<k>); throws otherwise.
SensorKind kind_of(const std::string& sensor_name);
// Channels per measurement; for the LRF per observation (range, bearing).
int channel_count(SensorKind kind);
std::vector<std::string> channel_names(SensorKind kind);
// True for angle channels (wrapped to (-pi, pi]): roll, pitch, yaw of the AHRS, azimuth and
// elevation of the USBL, bearing of the LRF.
std::vector<bool> angle_channels(SensorKind kind);

// Outliers of a sensor: the distributions are described in kfloc/sensors/outliers.hpp.
struct OutlierParams {
  double probability = 0.0;
  std::string distribution = "gaussian";
  double scale = 1.0;
  double low = 0.0;
  double high = 0.0;

  static const std::vector<std::string>& distributions();
};

struct CorrelatedParams {
  Eigen::VectorXd sigma;       // per channel, 0 = off
  double t_gap = 1.0;          // s
  bool shared = false;         // one term shared by every sensor of `group`
  std::string group;           // default: the sensor kind (all ranges share "range")
};

// The constant part is a property of one unit: a fleet's units differ by their data sheet's
// spread. With constant_sigma > 0 every run draws its unit's constant once,
// ~ N(constant, constant_sigma^2) per channel (kfloc/sensors/unit_errors.hpp); 0 = the
// same constant in every run.
struct BiasParams {
  Eigen::VectorXd constant;            // per channel (the mean of the draw)
  Eigen::VectorXd constant_sigma;      // per channel, sd of the per-run draw, 0 = none
  Eigen::VectorXd gauss_markov_sigma;  // stationary sigma per channel, 0 = off
  double gauss_markov_tau = 300.0;     // correlation time, s
};

// Wheel odometry of the differential-drive robot (docs/sensors.md, "Indoor scenario"):
// per interval, the ground travel d_w of wheel w is measured by its encoder as
//   rolled_w = d_w / (1 + e_w) + n_w (+ f_w |d_w| sign(d_w) when the wheel slips)
// with e_w the radius error, n ~ N(0, Sigma), Sigma_ww = k_w^2 |d_w|,
// Sigma_lr = correlation k_l k_r sqrt(|d_l| |d_r|), slip with probability
// slip_probability + slip_turn_probability |omega| per interval, f_w ~ Exp(mean
// slip_mean_fraction); the encoders count ticks of the accumulated rolled distance.
struct OdometryParams {
  double wheel_radius = 0.1;        // m, nominal (from robot:)
  double track = 0.5;               // m, nominal (from robot:)
  int ticks_per_revolution = 0;     // 0 = no quantisation
  Eigen::Vector2d wheel_radius_error = Eigen::Vector2d::Zero();  // left, right (fractions)
  double track_error = 0.0;         // true track = track (1 + track_error)
  Eigen::Vector2d k = Eigen::Vector2d::Zero();  // sqrt(m): sigma_w = k_w sqrt(|d_w|)
  double correlation = 0.0;         // between the left and right wheel noise
  double slip_probability = 0.0;    // per interval
  double slip_turn_probability = 0.0;  // per interval and rad/s of |omega|
  double slip_mean_fraction = 0.0;  // mean extra rolled fraction of a slipping wheel

  double tick() const;              // m of wheel travel per encoder tick (0: none)
};

// Laser range finder seeing point landmarks (docs/sensors.md, "Indoor scenario"):
// landmarks inside the field of view, min_range..max_range and in line of sight, each
// missed with miss_probability, else measured with range sigma_r = range_sigma +
// range_slope d, bearing sigma_b and correlation rho (full 2x2 covariance); plus
// Poisson(false_rate) false detections per scan, uniform in bearing and range.
struct LrfParams {
  double fov = 4.71238898038469;    // rad (270 deg), centred on the forward axis
  double min_range = 0.1;           // m
  double max_range = 30.0;          // m
  bool known_ids = true;            // false: every observation carries id -1
  double range_sigma = 0.0;         // m at d = 0
  double range_slope = 0.0;         // m per m of range
  double bearing_sigma = 0.0;       // rad
  double correlation = 0.0;         // range-bearing correlation coefficient
  double miss_probability = 0.0;
  double false_rate = 0.0;          // mean false detections per scan
  double range_resolution = 0.0;    // m, 0 = none
  double bearing_resolution = 0.0;  // rad, 0 = none

  double range_sigma_at(double d) const { return range_sigma + range_slope * d; }
};

struct SensorParams {
  std::string name;            // dvl, ahrs, depth, range1 ...
  SensorKind kind = SensorKind::dvl;
  int beacon_id = 0;           // ranges only

  double period = 0.0;         // nominal sample period dt, s
  double jitter_sigma = 0.0;   // sigma_t of the sample-time jitter, s
  double latency = 0.0;        // constant delay measurement -> publication, s
  bool time_of_flight = false; // ranges, USBL: add the slant range / sound_speed to the latency

  Eigen::MatrixXd noise_covariance;  // white Gaussian noise, full n x n
  double relative_sigma = 0.0;       // + independent N(0, (k |clean|)^2) per channel
  CorrelatedParams correlated;
  OutlierParams outliers;
  BiasParams bias;
  double scale_factor = 0.0;         // measured = (1 + s) clean + ... (the mean of the draw)
  double scale_factor_sigma = 0.0;   // sd of s drawn once per run (as bias.constant_sigma)
  Eigen::VectorXd resolution;        // quantisation step per channel, 0 = none
  double dropout_probability = 0.0;
  OdometryParams odometry;           // kind odometry only
  LrfParams lrf;                     // kind lrf only

  int channels() const { return channel_count(kind); }
};

// Built-in defaults of a sensor: everything off, period 0 (must be configured).
SensorParams default_params(const std::string& sensor_name);

// Reads the keys present in `c` on top of `base` (a preset section or an override);
// throws ConfigError naming file, key and line on bad values. Unknown keys are left to
// the caller's Config::finish().
SensorParams read_sensor_params(const Config& c, SensorParams base);

// Checks the combination (period set, jitter <= period / 10, ...); `where` names the
// configuration the sensor came from in the error message.
void validate(const SensorParams& p, const std::string& where);

// The complete, self-describing YAML section of a sensor (full covariance matrix, every
// key present), readable by read_sensor_params().
YAML::Node to_yaml(const SensorParams& p);

}  // namespace kfloc::scenario

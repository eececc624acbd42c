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
#include "kfloc/sensors/outliers.hpp"

namespace kfloc::sensors {

enum class SensorKind { dvl, ahrs, depth, range };

// "dvl", "ahrs", "depth", "range".
std::string kind_name(SensorKind kind);
// The kind of a sensor name: dvl, ahrs, depth, range<k> (k >= 1); throws otherwise.
SensorKind kind_of(const std::string& sensor_name);
int channel_count(SensorKind kind);
std::vector<std::string> channel_names(SensorKind kind);
// True for angle channels (wrapped to (-pi, pi]): roll, pitch, yaw of the AHRS.
std::vector<bool> angle_channels(SensorKind kind);

struct CorrelatedParams {
  Eigen::VectorXd sigma;       // per channel, 0 = off
  double t_gap = 1.0;          // s
  bool shared = false;         // one term shared by every sensor of `group`
  std::string group;           // default: the sensor kind (all ranges share "range")
};

struct BiasParams {
  Eigen::VectorXd constant;            // per channel
  Eigen::VectorXd gauss_markov_sigma;  // stationary sigma per channel, 0 = off
  double gauss_markov_tau = 300.0;     // correlation time, s
};

struct SensorParams {
  std::string name;            // dvl, ahrs, depth, range1 ...
  SensorKind kind = SensorKind::dvl;
  int beacon_id = 0;           // ranges only

  double period = 0.0;         // nominal sample period dt, s
  double jitter_sigma = 0.0;   // sigma_t of the sample-time jitter, s
  double latency = 0.0;        // constant delay measurement -> publication, s
  bool time_of_flight = false; // ranges: add range / sound_speed to the latency

  Eigen::MatrixXd noise_covariance;  // white Gaussian noise, full n x n
  double relative_sigma = 0.0;       // + independent N(0, (k |clean|)^2) per channel
  CorrelatedParams correlated;
  OutlierParams outliers;
  BiasParams bias;
  double scale_factor = 0.0;         // measured = (1 + s) clean + ...
  Eigen::VectorXd resolution;        // quantisation step per channel, 0 = none
  double dropout_probability = 0.0;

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

}  // namespace kfloc::sensors

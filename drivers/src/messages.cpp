#include "kfloc/sensors/messages.hpp"

#include <algorithm>
#include <cctype>

#include "kfloc/ahrs_t.hpp"
#include "kfloc/depth_t.hpp"
#include "kfloc/dvl_t.hpp"
#include "kfloc/lrf_scan_t.hpp"
#include "kfloc/range_t.hpp"
#include "kfloc/sensor_noise_t.hpp"
#include "kfloc/wheel_odometry_t.hpp"

namespace kfloc::sensors {
namespace {
std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

void copy3(const Eigen::Vector3d& v, double (&out)[3]) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}
Eigen::Vector3d vec3(const double (&in)[3]) { return {in[0], in[1], in[2]}; }
std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

std::string sensor_channel(const std::string& name) { return "SENSOR_" + upper(name); }
std::string noise_channel(const std::string& name) { return "SIM_NOISE_" + upper(name); }

truth_t to_message(const sim::TruthState& s, const std::string& vehicle) {
  truth_t m;
  m.utime = s.utime;
  m.seq = s.seq;
  m.vehicle = vehicle;
  copy3(s.position, m.position);
  copy3(s.attitude, m.attitude);
  copy3(s.velocity_world, m.velocity_world);
  copy3(s.velocity_body, m.velocity_body);
  copy3(s.angular_rate, m.angular_rate);
  return m;
}

bool from_message(const truth_t& m, sim::TruthState& s) {
  s.utime = m.utime;
  s.seq = m.seq;
  s.position = vec3(m.position);
  s.attitude = vec3(m.attitude);
  s.velocity_world = vec3(m.velocity_world);
  s.velocity_body = vec3(m.velocity_body);
  s.angular_rate = vec3(m.angular_rate);
  return m.utime >= 0 && s.finite();
}

scenario_t scenario_message(const Scenario& scenario, Utime utime, const std::string& resolved) {
  scenario_t m;
  m.utime = utime;
  m.name = scenario.name;
  m.path = scenario.file;
  m.seed = static_cast<std::int64_t>(scenario.seed);
  m.resolved_yaml = resolved;
  return m;
}

EncodedMessage encode_measurement(const Measurement& m) {
  const SensorParams& p = *m.params;
  const Eigen::VectorXd& z = m.noise.measured;
  EncodedMessage out{sensor_channel(p.name), {}};
  switch (p.kind) {
    case SensorKind::dvl: {
      dvl_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      copy3(z.head<3>(), msg.velocity);
      msg.bottom_lock = true;
      out.bytes = encode(msg);
      break;
    }
    case SensorKind::ahrs: {
      ahrs_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      copy3(z.head<3>(), msg.attitude);
      copy3(z.tail<3>(), msg.angular_rate);
      out.bytes = encode(msg);
      break;
    }
    case SensorKind::depth: {
      depth_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      msg.depth = z[0];
      out.bytes = encode(msg);
      break;
    }
    case SensorKind::range: {
      range_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      msg.beacon_id = p.beacon_id;
      msg.range = z[0];
      out.bytes = encode(msg);
      break;
    }
    case SensorKind::odometry: {
      // velocity and yaw rate as the robot computes them: nominal track, measured travel
      wheel_odometry_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      msg.dt = m.interval;
      msg.delta_left = z[0];
      msg.delta_right = z[1];
      msg.velocity = m.interval > 0.0 ? 0.5 * (z[0] + z[1]) / m.interval : 0.0;
      msg.yaw_rate = m.interval > 0.0 ? (z[1] - z[0]) / (p.odometry.track * m.interval) : 0.0;
      out.bytes = encode(msg);
      break;
    }
    case SensorKind::lrf: {
      lrf_scan_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      msg.num_observations = static_cast<std::int32_t>(m.landmark_ids.size());
      for (size_t i = 0; i < m.landmark_ids.size(); ++i) {
        landmark_observation_t o;
        o.landmark_id = m.landmark_ids[i];
        o.range = z[static_cast<Eigen::Index>(2 * i)];
        o.bearing = z[static_cast<Eigen::Index>(2 * i + 1)];
        msg.observations.push_back(o);
      }
      out.bytes = encode(msg);
      break;
    }
  }
  return out;
}

EncodedMessage encode_noise(const Measurement& m) {
  sensor_noise_t msg;
  msg.utime = m.utime;
  msg.seq = m.seq;
  msg.sensor = m.params->name;
  msg.latency = m.latency;
  msg.status = m.outcome == SampleOutcome::Measured  ? sensor_noise_t::STATUS_MEASURED
               : m.outcome == SampleOutcome::Dropout ? sensor_noise_t::STATUS_DROPOUT
                                                     : sensor_noise_t::STATUS_NO_TRUTH;
  if (m.outcome == SampleOutcome::NoTruth) {  // nothing was measured: no values
    msg.n = 0;
    return {noise_channel(m.params->name), encode(msg)};
  }
  msg.n = static_cast<std::int32_t>(m.clean.size());
  msg.clean = to_std(m.clean);
  msg.measured = to_std(m.noise.measured);
  msg.error = to_std(m.noise.error);
  msg.gaussian = to_std(m.noise.gaussian);
  msg.correlated = to_std(m.noise.correlated);
  msg.bias = to_std(m.noise.bias);
  msg.outlier = m.noise.outlier;
  return {noise_channel(m.params->name), encode(msg)};
}

}  // namespace kfloc::sensors

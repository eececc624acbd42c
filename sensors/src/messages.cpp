#include "kfloc/sensors/messages.hpp"

#include <algorithm>
#include <cctype>

#include "kfloc/ahrs_t.hpp"
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/depth_t.hpp"
#include "kfloc/dvl_t.hpp"
#include "kfloc/lrf_scan_t.hpp"
#include "kfloc/range_t.hpp"
#include "kfloc/sensor_noise_t.hpp"
#include "kfloc/sensors/sensor_models.hpp"
#include "kfloc/usbl_t.hpp"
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
std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

std::string sensor_channel(const std::string& name) { return "SENSOR_" + upper(name); }
std::string noise_channel(const std::string& name) { return "SIM_NOISE_" + upper(name); }

EncodedMessage encode_measurement(const Measurement& m) {
  const scenario::SensorParams& p = *m.params;
  const Eigen::VectorXd& z = m.noise.measured;
  EncodedMessage out{sensor_channel(p.name), {}};
  switch (p.kind) {
    case scenario::SensorKind::dvl: {
      dvl_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      copy3(z.head<3>(), msg.velocity);
      msg.bottom_lock = true;
      out.bytes = encode(msg);
      break;
    }
    case scenario::SensorKind::ahrs: {
      ahrs_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      copy3(z.head<3>(), msg.attitude);
      copy3(z.tail<3>(), msg.angular_rate);
      out.bytes = encode(msg);
      break;
    }
    case scenario::SensorKind::depth: {
      depth_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      msg.depth = z[0];
      out.bytes = encode(msg);
      break;
    }
    case scenario::SensorKind::range: {
      range_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      msg.beacon_id = p.beacon_id;
      msg.range = z[0];
      out.bytes = encode(msg);
      break;
    }
    case scenario::SensorKind::usbl: {
      usbl_t msg;
      msg.utime = m.utime;
      msg.seq = m.seq;
      copy3(m.anchor + usbl_offset(z[0], z[1], z[2]), msg.position);
      copy3(m.anchor, msg.transceiver);
      out.bytes = encode(msg);
      break;
    }
    case scenario::SensorKind::odometry: {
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
    case scenario::SensorKind::lrf: {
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

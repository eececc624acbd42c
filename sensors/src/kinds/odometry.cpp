// Wheel odometry: each wheel's travel over an interval, from its own source
// (WheelOdometrySource, wheel_odometry.hpp); published with the velocity and yaw rate the
// robot computes from it.
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/scenario/scenario.hpp"
#include "kfloc/sensors/sensor_models.hpp"
#include "kfloc/sensors/wheel_odometry.hpp"
#include "kfloc/wheel_odometry_t.hpp"

namespace kfloc::sensors::kinds {
namespace {

// velocity and yaw rate as the robot computes them: nominal track, measured travel
std::vector<std::uint8_t> encode_odometry(const Measurement& m) {
  const Eigen::VectorXd& z = m.noise.measured;
  auto msg = stamped<wheel_odometry_t>(m);
  msg.dt = m.interval;
  msg.delta_left = z[0];
  msg.delta_right = z[1];
  msg.velocity = m.interval > 0.0 ? 0.5 * (z[0] + z[1]) / m.interval : 0.0;
  msg.yaw_rate =
      m.interval > 0.0 ? (z[1] - z[0]) / (m.params->odometry.track * m.interval) : 0.0;
  return encode(msg);
}

std::unique_ptr<MeasurementSource> make_source(const scenario::Scenario& scenario,
                                               const scenario::SensorParams& p) {
  return std::make_unique<WheelOdometrySource>(p, scenario.seed);
}

}  // namespace

const SensorKindModel& odometry() {
  static constexpr SensorKindModel row{nullptr, encode_odometry, make_source};
  return row;
}

}  // namespace kfloc::sensors::kinds

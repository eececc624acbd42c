// Wheel odometry: the indoor motion input (velocity, yaw rate, each wheel's travel over the
// interval dt). The indoor model's builder reads its keys (indoor_estimator.cpp).
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/wheel_odometry_t.hpp"

namespace kfloc::estimator::kinds {
namespace {

// aux = the interval dt (s).
Decoded decode_odometry(const SensorSpec&, const void* data, int size, Measurement& m,
                        DecodedMessage& out) {
  wheel_odometry_t msg{};
  if (!decode_stamped(data, size, msg, m)) return Decoded::Malformed;
  m.z[OdometryZ::velocity] = msg.velocity;
  m.z[OdometryZ::yaw_rate] = msg.yaw_rate;
  m.z[OdometryZ::delta_left] = msg.delta_left;
  m.z[OdometryZ::delta_right] = msg.delta_right;
  m.aux = msg.dt;
  out.plausible = msg.dt >= 0.0 && msg.dt <= kMaxOdometryInterval;
  out.parts.push_back(m);
  return Decoded::Ok;
}

}  // namespace

const SensorKindInfo& odometry() {
  // velocity (m/s), yaw rate (rad/s), wheel travel (m)
  static constexpr SensorKindInfo row{SensorKind::Odometry, "odometry", "indoor", 4,
                                      {{-10.0, -20.0, -10.0, -10.0}, {10.0, 20.0, 10.0, 10.0}},
                                      decode_odometry, nullptr, {}};
  return row;
}

}  // namespace kfloc::estimator::kinds

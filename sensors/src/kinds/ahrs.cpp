// AHRS: roll, pitch, yaw (ZYX) and the body rates p, q, r.
#include "kfloc/ahrs_t.hpp"
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors::kinds {
namespace {

Eigen::VectorXd clean(const scenario::TruthState& s, const Eigen::Vector3d&) {
  Eigen::VectorXd z(6);
  z << s.attitude, s.angular_rate;
  return z;
}

std::vector<std::uint8_t> encode_ahrs(const Measurement& m) {
  auto msg = stamped<ahrs_t>(m);
  Eigen::Map<Eigen::Vector3d>(msg.attitude) = m.noise.measured.head<3>();
  Eigen::Map<Eigen::Vector3d>(msg.angular_rate) = m.noise.measured.tail<3>();
  return encode(msg);
}

}  // namespace

const SensorKindModel& ahrs() {
  static constexpr SensorKindModel row{clean, encode_ahrs, nullptr};
  return row;
}

}  // namespace kfloc::sensors::kinds

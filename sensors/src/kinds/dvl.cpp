// DVL: the velocity over ground in the body frame (u, v, w), published with bottom lock.
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/dvl_t.hpp"
#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors::kinds {
namespace {

Eigen::VectorXd clean(const scenario::TruthState& s, const Eigen::Vector3d&) {
  return s.velocity_body;
}

std::vector<std::uint8_t> encode_dvl(const Measurement& m) {
  auto msg = stamped<dvl_t>(m);
  Eigen::Map<Eigen::Vector3d>(msg.velocity) = m.noise.measured.head<3>();
  msg.bottom_lock = true;
  return encode(msg);
}

}  // namespace

const SensorKindModel& dvl() {
  static constexpr SensorKindModel row{clean, encode_dvl, nullptr};
  return row;
}

}  // namespace kfloc::sensors::kinds

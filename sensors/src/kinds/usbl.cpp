// USBL: (r, azimuth, elevation) of p seen from the transceiver T: with D = p - T, r = |D|,
// azimuth = atan2(D_e, D_n), elevation = atan2(D_d, |D_ne|) (positive down); published as
// the position fix T + usbl_offset(r, azimuth, elevation), with T.
#include <cmath>

#include "kfloc/common/lcm_io.hpp"
#include "kfloc/sensors/sensor_models.hpp"
#include "kfloc/usbl_t.hpp"

namespace kfloc::sensors {

Eigen::Vector3d usbl_offset(double range, double azimuth, double elevation) {
  const double horizontal = range * std::cos(elevation);
  return {horizontal * std::cos(azimuth), horizontal * std::sin(azimuth),
          range * std::sin(elevation)};
}

namespace kinds {
namespace {

Eigen::VectorXd clean(const scenario::TruthState& s, const Eigen::Vector3d& transceiver) {
  const Eigen::Vector3d d = s.position - transceiver;
  Eigen::VectorXd z(3);
  z << d.norm(), std::atan2(d.y(), d.x()), std::atan2(d.z(), d.head<2>().norm());
  return z;
}

std::vector<std::uint8_t> encode_usbl(const Measurement& m) {
  const Eigen::VectorXd& z = m.noise.measured;
  auto msg = stamped<usbl_t>(m);
  Eigen::Map<Eigen::Vector3d>(msg.position) = m.anchor + usbl_offset(z[0], z[1], z[2]);
  Eigen::Map<Eigen::Vector3d>(msg.transceiver) = m.anchor;
  return encode(msg);
}

}  // namespace

const SensorKindModel& usbl() {
  static constexpr SensorKindModel row{clean, encode_usbl, nullptr};
  return row;
}

}  // namespace kinds
}  // namespace kfloc::sensors

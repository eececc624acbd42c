#include "kfloc/sensors/sensor_models.hpp"

#include <cmath>

namespace kfloc::sensors {

Eigen::VectorXd clean_dvl(const scenario::TruthState& s) { return s.velocity_body; }

Eigen::VectorXd clean_ahrs(const scenario::TruthState& s) {
  Eigen::VectorXd z(6);
  z << s.attitude, s.angular_rate;
  return z;
}

Eigen::VectorXd clean_depth(const scenario::TruthState& s) {
  return Eigen::VectorXd::Constant(1, s.position.z());
}

Eigen::VectorXd clean_range(const scenario::TruthState& s, const Eigen::Vector3d& beacon) {
  return Eigen::VectorXd::Constant(1, (beacon - s.position).norm());
}

Eigen::VectorXd clean_usbl(const scenario::TruthState& s, const Eigen::Vector3d& transceiver) {
  const Eigen::Vector3d d = s.position - transceiver;
  Eigen::VectorXd z(3);
  z << d.norm(), std::atan2(d.y(), d.x()), std::atan2(d.z(), d.head<2>().norm());
  return z;
}

Eigen::Vector3d usbl_offset(double range, double azimuth, double elevation) {
  const double horizontal = range * std::cos(elevation);
  return {horizontal * std::cos(azimuth), horizontal * std::sin(azimuth),
          range * std::sin(elevation)};
}

Eigen::VectorXd clean_measurement(scenario::SensorKind kind, const scenario::TruthState& s,
                                  const Eigen::Vector3d& anchor) {
  switch (kind) {
    case scenario::SensorKind::dvl: return clean_dvl(s);
    case scenario::SensorKind::ahrs: return clean_ahrs(s);
    case scenario::SensorKind::depth: return clean_depth(s);
    case scenario::SensorKind::range: return clean_range(s, anchor);
    case scenario::SensorKind::usbl: return clean_usbl(s, anchor);
    case scenario::SensorKind::odometry:  // measured over intervals: WheelOdometrySource
    case scenario::SensorKind::lrf:       // variable number of observations: LrfSource
      break;
  }
  return {};
}

}  // namespace kfloc::sensors

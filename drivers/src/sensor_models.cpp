#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors {

Eigen::VectorXd clean_dvl(const sim::TruthState& s) { return s.velocity_body; }

Eigen::VectorXd clean_ahrs(const sim::TruthState& s) {
  Eigen::VectorXd z(6);
  z << s.attitude, s.angular_rate;
  return z;
}

Eigen::VectorXd clean_depth(const sim::TruthState& s) {
  return Eigen::VectorXd::Constant(1, s.position.z());
}

Eigen::VectorXd clean_range(const sim::TruthState& s, const Eigen::Vector3d& beacon) {
  return Eigen::VectorXd::Constant(1, (beacon - s.position).norm());
}

Eigen::VectorXd clean_measurement(SensorKind kind, const sim::TruthState& s,
                                  const Eigen::Vector3d& beacon) {
  switch (kind) {
    case SensorKind::dvl: return clean_dvl(s);
    case SensorKind::ahrs: return clean_ahrs(s);
    case SensorKind::depth: return clean_depth(s);
    case SensorKind::range: return clean_range(s, beacon);
    case SensorKind::odometry:  // measured over intervals: WheelOdometrySource
    case SensorKind::lrf:       // variable number of observations: LrfSource
      break;
  }
  return {};
}

}  // namespace kfloc::sensors

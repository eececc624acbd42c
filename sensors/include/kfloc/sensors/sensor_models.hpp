#pragma once
// Sensor models: the noise-free measurement of each sensor from the true state.
//   DVL    velocity over ground in the body frame (u, v, w)
//   AHRS   roll, pitch, yaw (ZYX) and body rates p, q, r
//   depth  d = z (world z, positive down)
//   range  r_k = |B_k - p|, the 3-D slant range to beacon k (thesis Table 2.6 with Bz)
//   USBL   (r, azimuth, elevation) of p seen from the transceiver T: with D = p - T,
//          r = |D|, azimuth = atan2(D_e, D_n), elevation = atan2(D_d, |D_ne|) (positive
//          down); published as the position fix T + usbl_offset(r, azimuth, elevation)

#include <Eigen/Dense>

#include "kfloc/scenario/sensor_params.hpp"
#include "kfloc/scenario/truth_state.hpp"

namespace kfloc::sensors {

Eigen::VectorXd clean_dvl(const scenario::TruthState& s);
Eigen::VectorXd clean_ahrs(const scenario::TruthState& s);
Eigen::VectorXd clean_depth(const scenario::TruthState& s);
Eigen::VectorXd clean_range(const scenario::TruthState& s, const Eigen::Vector3d& beacon);
Eigen::VectorXd clean_usbl(const scenario::TruthState& s, const Eigen::Vector3d& transceiver);
// The NED offset from the transceiver of a (slant range, azimuth, elevation) triple.
Eigen::Vector3d usbl_offset(double range, double azimuth, double elevation);

// Dispatch on the kind (anchor: the range's beacon or the USBL's transceiver).
Eigen::VectorXd clean_measurement(scenario::SensorKind kind, const scenario::TruthState& s,
                                  const Eigen::Vector3d& anchor);

}  // namespace kfloc::sensors

#pragma once
// Sensor models: the noise-free measurement of each sensor from the true state.
//   DVL    velocity over ground in the body frame (u, v, w)
//   AHRS   roll, pitch, yaw (ZYX) and body rates p, q, r
//   depth  d = z (world z, positive down)
//   range  r_k = |B_k - p|, the 3-D slant range to beacon k (thesis Table 2.6 with Bz)

#include <Eigen/Dense>

#include "kfloc/scenario/sensor_params.hpp"
#include "kfloc/scenario/truth_state.hpp"

namespace kfloc::sensors {

Eigen::VectorXd clean_dvl(const scenario::TruthState& s);
Eigen::VectorXd clean_ahrs(const scenario::TruthState& s);
Eigen::VectorXd clean_depth(const scenario::TruthState& s);
Eigen::VectorXd clean_range(const scenario::TruthState& s, const Eigen::Vector3d& beacon);

// Dispatch on the kind (beacon is used by ranges only).
Eigen::VectorXd clean_measurement(scenario::SensorKind kind, const scenario::TruthState& s,
                                  const Eigen::Vector3d& beacon);

}  // namespace kfloc::sensors

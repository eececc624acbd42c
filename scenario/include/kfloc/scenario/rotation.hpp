#pragma once
// ZYX (yaw-pitch-roll) Euler angles: the attitude convention of the whole project.
// World frame NED (x north, y east, z down), body frame x forward, y starboard, z down.
// R = Rz(yaw) * Ry(pitch) * Rx(roll) maps body vectors into the world frame.

#include <Eigen/Dense>

#include "kfloc/common/angles.hpp"

namespace kfloc::scenario {

using Vec3 = Eigen::Vector3d;

// Body-to-world rotation of the ZYX Euler angles rpy = (roll, pitch, yaw).
Eigen::Matrix3d rotation_zyx(const Vec3& rpy);

// Euler angle rates (roll_dot, pitch_dot, yaw_dot) from body rates (p, q, r).
// Singular at pitch = +-90 deg, which an underwater vehicle never reaches.
Vec3 euler_rates(const Vec3& rpy, const Vec3& body_rates);

// Body rates (p, q, r) from Euler angle rates: the inverse of euler_rates().
Vec3 body_rates(const Vec3& rpy, const Vec3& euler_dot);

}  // namespace kfloc::scenario

#pragma once
// Body-to-world rotation from roll, pitch, yaw (ZYX / aerospace convention, NED world, body
// x forward, y starboard, z down):  R_nb = Rz(yaw) Ry(pitch) Rx(roll),  v_n = R_nb v_b.
// rotate_jacobian gives d(R_nb v)/d(roll, pitch, yaw) for the attitude-uncertainty term of Q.
#include <cmath>

#include <Eigen/Core>

namespace kfloc::models {

struct RotationFactors {
  Eigen::Matrix3d x, y, z;     // Rx(roll), Ry(pitch), Rz(yaw)
  Eigen::Matrix3d dx, dy, dz;  // their derivatives w.r.t. their own angle
};

inline RotationFactors rotation_factors(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  RotationFactors r;
  r.x << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  r.y << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  r.z << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  r.dx << 0, 0, 0, 0, -sr, -cr, 0, cr, -sr;
  r.dy << -sp, 0, cp, 0, 0, 0, -cp, 0, -sp;
  r.dz << -sy, -cy, 0, cy, -sy, 0, 0, 0, 0;
  return r;
}

inline Eigen::Matrix3d body_to_world(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Eigen::Matrix3d R;  // Rz(yaw) Ry(pitch) Rx(roll), multiplied out
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

// Columns: d(R_nb v)/d roll, d pitch, d yaw.
inline Eigen::Matrix3d rotate_jacobian(double roll, double pitch, double yaw,
                                       const Eigen::Vector3d& v) {
  const RotationFactors r = rotation_factors(roll, pitch, yaw);
  Eigen::Matrix3d J;
  J.col(0) = r.z * r.y * r.dx * v;
  J.col(1) = r.z * r.dy * r.x * v;
  J.col(2) = r.dz * r.y * r.x * v;
  return J;
}

}  // namespace kfloc::models

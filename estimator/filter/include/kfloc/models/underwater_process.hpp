#pragma once
// Underwater vehicle process model (see docs/models.md, "Underwater").
//
// State x = [n, e, d, u, v, w]: position in the world NED frame (m) and velocity in the BODY
// frame (m/s). Input: attitude (roll, pitch, yaw in rad, from the AHRS) and optionally its
// covariance. Continuous model with the attitude held over the step:
//   p_dot = R_nb(att) v_b,   v_b_dot = a,   a ~ white noise, spectral density Sa (3x3, body
//   axes, (m/s^2)^2/Hz = m^2/s^3; full matrix allowed)
// Discrete (exact for constant R_nb over dt):
//   f(x) = [p + R v dt; v],   F = [I, R dt; 0, I]
//   Q = [R Sa R' dt^3/3, R Sa dt^2/2; Sa R' dt^2/2, Sa dt]
//       + (optional) [J Satt J' dt^2, 0; 0, 0],  J = d(R v)/d(roll,pitch,yaw)
// The last term carries the AHRS error (covariance Satt) through p <- p + R(att + e) v dt
// to first order; it grows with speed. It treats the attitude error as independent between
// steps, which understates a slowly varying AHRS bias; the default is therefore off.
#include <Eigen/Core>

#include "kfloc/filter/model_base.hpp"
#include "kfloc/models/rotation.hpp"

namespace kfloc::models {

namespace uw {
// Indices into the underwater state.
enum Index : int { kN = 0, kE = 1, kD = 2, kU = 3, kV = 4, kW = 5 };
inline constexpr int kStateDim = 6;
}  // namespace uw

struct Attitude {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
  // Covariance of (roll, pitch, yaw) in rad^2; used only when the model inflates Q with it.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();

  // R_nb(roll, pitch, yaw), recomputed only when the angles changed since the last call: the
  // UKF evaluates f at 2N + 1 sigma points with the same input, and the trigonometry would
  // otherwise dominate its prediction. (The cache makes one Attitude object unsafe to share
  // between threads; copies are independent.)
  const Eigen::Matrix3d& rotation() const {
    if (roll != cached_[0] || pitch != cached_[1] || yaw != cached_[2]) {
      R_ = body_to_world(roll, pitch, yaw);
      cached_[0] = roll;
      cached_[1] = pitch;
      cached_[2] = yaw;
    }
    return R_;
  }

 private:
  mutable Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  mutable double cached_[3] = {0.0, 0.0, 0.0};  // R_ above is R_nb(0, 0, 0)
};

class UnderwaterProcess : public filter::ProcessModelBase<uw::kStateDim> {
 public:
  using Input = Attitude;
  using StateT = filter::State<N>;

  // accel_psd: Sa, body-frame spectral density of the acceleration (m^2/s^3).
  explicit UnderwaterProcess(const Eigen::Matrix3d& accel_psd = Eigen::Matrix3d::Identity() * 0.01,
                             bool use_attitude_covariance = false)
      : Sa_(accel_psd), use_attitude_covariance_(use_attitude_covariance) {}

  const Eigen::Matrix3d& accel_psd() const { return Sa_; }
  bool uses_attitude_covariance() const { return use_attitude_covariance_; }

  StateT f(const StateT& x, const Input& u, double dt) const {
    const Eigen::Matrix3d& R = u.rotation();
    StateT out = x;
    out.head<3>() += R * x.tail<3>() * dt;
    return out;
  }

  filter::Jacobian<N, N> F(const StateT& /*x*/, const Input& u, double dt) const {
    filter::Jacobian<N, N> J = filter::Jacobian<N, N>::Identity();
    J.topRightCorner<3, 3>() = u.rotation() * dt;
    return J;
  }

  filter::Covariance<N> Q(const StateT& x, const Input& u, double dt) const {
    const Eigen::Matrix3d& R = u.rotation();
    const double dt2 = dt * dt;
    filter::Covariance<N> q;
    q.topLeftCorner<3, 3>() = R * Sa_ * R.transpose() * (dt2 * dt / 3.0);
    q.topRightCorner<3, 3>() = R * Sa_ * (dt2 / 2.0);
    q.bottomLeftCorner<3, 3>() = Sa_ * R.transpose() * (dt2 / 2.0);
    q.bottomRightCorner<3, 3>() = Sa_ * dt;
    if (use_attitude_covariance_) {
      const Eigen::Matrix3d J = rotate_jacobian(u.roll, u.pitch, u.yaw, x.tail<3>());
      q.topLeftCorner<3, 3>() += J * u.covariance * J.transpose() * dt2;
    }
    return q;
  }

 private:
  Eigen::Matrix3d Sa_;
  bool use_attitude_covariance_;
};

}  // namespace kfloc::models

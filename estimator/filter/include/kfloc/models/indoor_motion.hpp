#pragma once
// Differential-drive robot driven by wheel odometry (see docs/models.md, "Indoor robot").
//
// State x = [x, y, theta]: position in the planar world frame (m) and heading (rad, CCW from
// +x, an angle component). Input u = (ds, dth): the travelled distance and the heading change
// over the step, from the measured wheel travel dl, dr and the nominal track b:
//   ds = (dl + dr) / 2,   dth = (dr - dl) / b
// Noise w = (w_s, w_th) enters through the input (non-additive, W = 2, so the UKF runs the
// augmented loop):  s = ds + w_s,  a = dth + w_th.
// Motion over the step: an arc of length s turning by a (constant wheel speeds over the step).
// Its chord has length s k(a), k(a) = sinc(a / 2) = sin(a/2) / (a/2), and points along the
// mean heading phi = theta + a/2, which gives one formula for arcs and straight lines:
//   f(x, u, w) = [x + s k(a) cos(phi),  y + s k(a) sin(phi),  theta + a]
//   F = df/dx = [1 0 -s k sin(phi); 0 1 s k cos(phi); 0 0 1]
//   G = df/dw = [k cos(phi)   s k'(a) cos(phi) - s k sin(phi) / 2;
//                k sin(phi)   s k'(a) sin(phi) + s k cos(phi) / 2;
//                0            1]
//   k'(a) = (cos(a/2) - k(a)) / a   (series for small a).
// Noise covariance of w (full 2 x 2, grows with the motion):
//   Sigma_w = J Sigma_wheels J' + |ds| A + dt C + eps I,  J = d(ds, dth)/d(dl, dr)
//           = [1/2 1/2; -1/b 1/b]
//   Sigma_wheels = [kw^2 |dl|                 rho kw^2 sqrt(|dl||dr|);
//                   rho kw^2 sqrt(|dl||dr|)   kw^2 |dr|]
// kw: wheel travel error (m per sqrt(m) travelled: a random walk per wheel), rho: correlation
// of the two wheels' errors (common slip); A: extra covariance of (ds, dth) per metre travelled
// (full: e.g. heading errors that come with distance, floor unevenness); C: per second (slip
// while standing, unmodelled motion). eps = 1e-12 keeps Sigma_w positive definite for a robot
// at rest (the augmented UKF factorises blkdiag(P, Sigma_w)). With `diagonal` the off-diagonal
// term of Sigma_w is dropped: the "diagonal-only motion covariance" of the experiments.
// Even with rho = 0 and A diagonal, Sigma_w has an off-diagonal term whenever |dl| != |dr|
// (turning): kw^2 (|dr| - |dl|) / (2 b).
// Extrapolated motion: a step that no odometry covers (the engine predicts at the latest
// rate) carries the error of a speed and turn rate that may have changed since. With a_v, a_w
// the standard deviations of the robot's (linear, angular) acceleration, that error grows as
// a T^2 / 2 with the time T since the last odometry, so a step extrapolated over (T1, T2]
// adds
//   Sigma_w += diag(a_v^2, a_w^2) (T2^4 - T1^4) / 4
// (increments of the variance at T2: consecutive extrapolated steps add up to the variance
// of one step over the whole span). Small for the estimate published ahead of the fused data
// (T about the fusion lag), it keeps the filter honest when odometry stalls. Beyond
// `stale_after` s without odometry the engine takes the robot to be at rest, but it may be
// moving at up to v_max, w_max: the error then grows as v_max (T - T0), T0 = stale_after,
//   Sigma_w += diag(v_max^2, w_max^2) ((T2 - T0)+^2 - (T1 - T0)+^2).
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "kfloc/filter/model_base.hpp"

namespace kfloc::models {

namespace indoor {
enum Index : int { kX = 0, kY = 1, kTheta = 2 };
inline constexpr int kStateDim = 3;
}  // namespace indoor

// Travelled distance and heading change over one prediction step.
struct OdometryIncrement {
  double ds = 0.0;   // m
  double dth = 0.0;  // rad
  // Extrapolated part of the step: (from, to] in s since the end of the latest odometry
  // interval (both 0 when odometry covers the step).
  double extrapolated_from = 0.0;
  double extrapolated_to = 0.0;
};

struct OdometryNoise {
  double wheel_sigma = 0.01;        // kw, m / sqrt(m): sd of a wheel's travel error after 1 m
  double wheel_correlation = 0.0;   // rho in (-1, 1)
  Eigen::Matrix2d per_metre = Eigen::Matrix2d::Zero();   // A, of (ds [m], dth [rad]) per m
  Eigen::Matrix2d per_second = Eigen::Matrix2d::Zero();  // C, per s
  bool diagonal = false;            // drop the off-diagonal term of Sigma_w
  double extrapolation_acceleration = 0.0;          // a_v, m/s^2 (standard deviation)
  double extrapolation_angular_acceleration = 0.0;  // a_w, rad/s^2 (standard deviation)
  double stale_after = 0.5;                         // T0, s: then taken at rest, and
  double stale_speed = 0.0;                         // v_max, m/s
  double stale_turn_rate = 0.0;                     // w_max, rad/s
};

class DiffDriveProcess : public filter::ProcessModelBase<indoor::kStateDim, indoor::kTheta> {
 public:
  static constexpr int W = 2;
  using Input = OdometryIncrement;
  using StateT = filter::State<N>;
  static constexpr double kFloor = 1e-12;  // eps of Sigma_w

  explicit DiffDriveProcess(double track = 0.5, OdometryNoise noise = {})
      : track_(track), noise_(noise) {}

  double track() const { return track_; }
  const OdometryNoise& noise() const { return noise_; }

  // The input from the wheel travel over a step.
  Input from_wheels(double delta_left, double delta_right) const {
    return {0.5 * (delta_left + delta_right), (delta_right - delta_left) / track_};
  }

  // k(a) = sinc(a/2) and its derivative; series below |a| = 1e-3 rad (error < 1e-16).
  static double chord_factor(double a) {
    if (std::abs(a) < 1e-3) return 1.0 - a * a / 24.0;
    return std::sin(0.5 * a) / (0.5 * a);
  }
  static double chord_factor_derivative(double a) {
    if (std::abs(a) < 1e-3) return -a / 12.0 + a * a * a / 480.0;
    return (std::cos(0.5 * a) - chord_factor(a)) / a;
  }

  StateT f(const StateT& x, const Input& u, const filter::Noise<W>& w, double /*dt*/) const {
    const double s = u.ds + w[0];
    const double a = u.dth + w[1];
    const double chord = s * chord_factor(a);
    const double phi = x[indoor::kTheta] + 0.5 * a;
    return StateT(x[indoor::kX] + chord * std::cos(phi), x[indoor::kY] + chord * std::sin(phi),
                  x[indoor::kTheta] + a);
  }

  filter::Jacobian<N, N> F(const StateT& x, const Input& u, double /*dt*/) const {
    const double chord = u.ds * chord_factor(u.dth);
    const double phi = x[indoor::kTheta] + 0.5 * u.dth;
    filter::Jacobian<N, N> J = filter::Jacobian<N, N>::Identity();
    J(0, 2) = -chord * std::sin(phi);
    J(1, 2) = chord * std::cos(phi);
    return J;
  }

  // out = F P F' from the structure of F = I + f e_theta', f = (F(0,2), F(1,2), 0):
  //   F P F' = P + f P_theta' + P_theta f' + P_theta,theta f f',  P_theta = column theta of P.
  void propagate_covariance(const StateT& x, const filter::Covariance<N>& P, const Input& u,
                            double /*dt*/, filter::Covariance<N>& out) const {
    const double chord = u.ds * chord_factor(u.dth);
    const double phi = x[indoor::kTheta] + 0.5 * u.dth;
    const Eigen::Vector3d f(-chord * std::sin(phi), chord * std::cos(phi), 0.0);
    const Eigen::Vector3d p = P.col(indoor::kTheta);
    out = P;
    out.noalias() += f * p.transpose();
    out.noalias() += p * f.transpose();
    out.noalias() += (P(indoor::kTheta, indoor::kTheta) * f) * f.transpose();
  }

  filter::Jacobian<N, W> G(const StateT& x, const Input& u, double /*dt*/) const {
    const double k = chord_factor(u.dth);
    const double dk = chord_factor_derivative(u.dth);
    const double phi = x[indoor::kTheta] + 0.5 * u.dth;
    const double c = std::cos(phi), s = std::sin(phi);
    const double chord = u.ds * k;
    filter::Jacobian<N, W> J;
    J << k * c, u.ds * dk * c - 0.5 * chord * s,
         k * s, u.ds * dk * s + 0.5 * chord * c,
         0.0, 1.0;
    return J;
  }

  filter::Covariance<W> noise_covariance(const StateT& /*x*/, const Input& u, double dt) const {
    const double dl = std::abs(u.ds - 0.5 * track_ * u.dth);
    const double dr = std::abs(u.ds + 0.5 * track_ * u.dth);
    const double kw2 = noise_.wheel_sigma * noise_.wheel_sigma;
    filter::Covariance<W> wheels;
    wheels << kw2 * dl, noise_.wheel_correlation * kw2 * std::sqrt(dl * dr),
              noise_.wheel_correlation * kw2 * std::sqrt(dl * dr), kw2 * dr;
    filter::Jacobian<W, W> J;
    J << 0.5, 0.5, -1.0 / track_, 1.0 / track_;
    filter::Covariance<W> Q = J * wheels * J.transpose();
    Q += std::abs(u.ds) * noise_.per_metre + std::abs(dt) * noise_.per_second;
    if (u.extrapolated_to > u.extrapolated_from) {
      const auto pow4 = [](double t) { return t * t * t * t; };
      const double growth = 0.25 * (pow4(u.extrapolated_to) - pow4(u.extrapolated_from));
      Q(0, 0) += noise_.extrapolation_acceleration * noise_.extrapolation_acceleration * growth;
      Q(1, 1) += noise_.extrapolation_angular_acceleration *
                 noise_.extrapolation_angular_acceleration * growth;
      const auto stale = [&](double t) {
        const double beyond = std::max(0.0, t - noise_.stale_after);
        return beyond * beyond;
      };
      const double unknown = stale(u.extrapolated_to) - stale(u.extrapolated_from);
      Q(0, 0) += noise_.stale_speed * noise_.stale_speed * unknown;
      Q(1, 1) += noise_.stale_turn_rate * noise_.stale_turn_rate * unknown;
    }
    Q += kFloor * filter::Covariance<W>::Identity();
    Q(0, 1) = Q(1, 0) = noise_.diagonal ? 0.0 : 0.5 * (Q(0, 1) + Q(1, 0));  // exactly symmetric
    return Q;
  }

 private:
  double track_;
  OdometryNoise noise_;
};

}  // namespace kfloc::models

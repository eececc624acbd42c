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
//
// The sensor-error variant (N = 11) appends the time-correlated errors of the sensors as
// first-order Gauss-Markov states, x = [n, e, d, u, v, w, bu, bv, bw, bd, br]: the DVL error
// per body axis, the depth error and one range error common to every beacon (sound speed,
// clock). Each obeys b_dot = -b / tau + white noise with stationary standard deviation sigma:
//   b_k+1 = phi b_k,  phi = exp(-dt / tau),  Q_b = sigma^2 (1 - phi^2)   (exact)
// so the filter separates a slowly varying error from the vehicle's motion instead of
// treating every sample as independent.
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "kfloc/filter/model_base.hpp"
#include "kfloc/models/rotation.hpp"

namespace kfloc::models {

namespace uw {
// Indices into the underwater state.
enum Index : int {
  kN = 0, kE = 1, kD = 2, kU = 3, kV = 4, kW = 5,        // vehicle
  kBu = 6, kBv = 7, kBw = 8, kBd = 9, kBr = 10,          // sensor errors (N = 11 only)
};
inline constexpr int kStateDim = 6;
inline constexpr int kSensorErrorStateDim = 11;
}  // namespace uw

// A first-order Gauss-Markov error: stationary standard deviation sigma, correlation time tau.
struct GaussMarkov {
  double sigma = 0.0;
  double tau = 1.0;  // s
};

// The Gauss-Markov errors of the N = 11 state, in state order (bu, bv, bw, bd, br).
struct SensorErrors {
  std::array<GaussMarkov, 5> terms{};

  GaussMarkov& dvl(int axis) { return terms[static_cast<std::size_t>(axis)]; }
  GaussMarkov& depth() { return terms[3]; }
  GaussMarkov& range() { return terms[4]; }
  // Each sigma > 0 and tau > 0 (a zero sigma would leave a state with no variance).
  bool valid() const {
    for (const auto& t : terms) {
      if (!(t.sigma > 0.0 && t.tau > 0.0 && std::isfinite(t.sigma) && std::isfinite(t.tau))) {
        return false;
      }
    }
    return true;
  }
};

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

template <int N_>
class UnderwaterProcessT : public filter::ProcessModelBase<N_> {
  static_assert(N_ == uw::kStateDim || N_ == uw::kSensorErrorStateDim,
                "the underwater state has 6 (vehicle) or 11 (vehicle and sensor errors) states");

 public:
  static constexpr int N = N_;
  static constexpr bool kHasSensorErrors = N_ == uw::kSensorErrorStateDim;
  using Input = Attitude;
  using StateT = filter::State<N>;

  // accel_psd: Sa, body-frame spectral density of the acceleration (m^2/s^3). errors: the
  // Gauss-Markov terms of the N = 11 state (ignored for N = 6).
  explicit UnderwaterProcessT(
      const Eigen::Matrix3d& accel_psd = Eigen::Matrix3d::Identity() * 0.01,
      bool use_attitude_covariance = false, const SensorErrors& errors = SensorErrors{})
      : Sa_(accel_psd), use_attitude_covariance_(use_attitude_covariance), errors_(errors) {}

  const Eigen::Matrix3d& accel_psd() const { return Sa_; }
  bool uses_attitude_covariance() const { return use_attitude_covariance_; }
  const SensorErrors& sensor_errors() const { return errors_; }

  StateT f(const StateT& x, const Input& u, double dt) const {
    const Eigen::Matrix3d& R = u.rotation();
    StateT out = x;
    out.template head<3>() += R * x.template segment<3>(uw::kU) * dt;
    if constexpr (kHasSensorErrors) {
      for (int i = 0; i < 5; ++i) out[uw::kBu + i] *= decay(i, dt);
    }
    return out;
  }

  filter::Jacobian<N, N> F(const StateT& /*x*/, const Input& u, double dt) const {
    filter::Jacobian<N, N> J = filter::Jacobian<N, N>::Identity();
    J.template block<3, 3>(uw::kN, uw::kU) = u.rotation() * dt;
    if constexpr (kHasSensorErrors) {
      for (int i = 0; i < 5; ++i) J(uw::kBu + i, uw::kBu + i) = decay(i, dt);
    }
    return J;
  }

  // out = F P F' from the structure of F = [I, A, 0; 0, I, 0; 0, 0, D], A = R dt,
  // D = diag(phi): rows p += A rows v, then columns p += columns v A', then rows and columns
  // of the error states scaled by phi. O(N) 3 x 3 products instead of two dense N x N ones.
  void propagate_covariance(const StateT& /*x*/, const filter::Covariance<N>& P, const Input& u,
                            double dt, filter::Covariance<N>& out) const {
    const Eigen::Matrix3d A = u.rotation() * dt;
    out = P;
    out.template topRows<3>().noalias() += A * P.template middleRows<3>(uw::kU);
    out.template leftCols<3>().noalias() += out.template middleCols<3>(uw::kU) * A.transpose();
    if constexpr (kHasSensorErrors) {
      for (int i = 0; i < 5; ++i) {
        const double phi = decay(i, dt);
        out.row(uw::kBu + i) *= phi;
        out.col(uw::kBu + i) *= phi;
      }
    }
  }

  filter::Covariance<N> Q(const StateT& x, const Input& u, double dt) const {
    const Eigen::Matrix3d& R = u.rotation();
    const double dt2 = dt * dt;
    filter::Covariance<N> q = filter::Covariance<N>::Zero();
    q.template block<3, 3>(uw::kN, uw::kN) = R * Sa_ * R.transpose() * (dt2 * dt / 3.0);
    q.template block<3, 3>(uw::kN, uw::kU) = R * Sa_ * (dt2 / 2.0);
    q.template block<3, 3>(uw::kU, uw::kN) = Sa_ * R.transpose() * (dt2 / 2.0);
    q.template block<3, 3>(uw::kU, uw::kU) = Sa_ * dt;
    if (use_attitude_covariance_) {
      const Eigen::Matrix3d J =
          rotate_jacobian(u.roll, u.pitch, u.yaw, x.template segment<3>(uw::kU));
      q.template block<3, 3>(uw::kN, uw::kN) += J * u.covariance * J.transpose() * dt2;
    }
    if constexpr (kHasSensorErrors) {
      for (int i = 0; i < 5; ++i) {
        const double phi = decay(i, dt);
        const double sigma = errors_.terms[static_cast<std::size_t>(i)].sigma;
        q(uw::kBu + i, uw::kBu + i) = sigma * sigma * (1.0 - phi * phi);
      }
    }
    return q;
  }

 private:
  // phi = exp(-dt / tau) per term, recomputed only when dt changed since the last call: the UKF
  // evaluates f at 2N + 1 sigma points with the same dt, and F and Q need phi again. (As with
  // Attitude::rotation(), the cache makes one model object unsafe to share between threads.)
  double decay(int term, double dt) const {
    if (dt != decay_dt_) {
      for (std::size_t i = 0; i < decay_.size(); ++i) decay_[i] = std::exp(-dt / errors_.terms[i].tau);
      decay_dt_ = dt;
    }
    return decay_[static_cast<std::size_t>(term)];
  }

  Eigen::Matrix3d Sa_;
  bool use_attitude_covariance_;
  SensorErrors errors_;
  mutable double decay_dt_ = std::numeric_limits<double>::quiet_NaN();  // NaN != any dt
  mutable std::array<double, 5> decay_{};
};

// The vehicle alone, and the vehicle with its sensors' correlated errors.
using UnderwaterProcess = UnderwaterProcessT<uw::kStateDim>;
using UnderwaterSensorErrorProcess = UnderwaterProcessT<uw::kSensorErrorStateDim>;

}  // namespace kfloc::models

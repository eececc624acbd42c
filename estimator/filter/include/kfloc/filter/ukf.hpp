#pragma once
// Unscented Kalman filter over a process model type; same interface as Ekf<Process>
// (initialize, predict, innovate, correct, update, state, covariance), so an engine can be
// templated on the filter.
//
//   Ukf<Process> ukf(UnscentedParams{alpha, beta, kappa});   // throws on invalid parameters
//
// Equations (scaled unscented transform, see unscented.hpp for sigma points and weights):
//   predict, additive noise (n = N):
//     chi = sigma_points(x, P);  Y_k = f(chi_k, u, dt)
//     x <- mean_Wm(Y);  P <- sum_k Wc_k r_k r_k' + Q,  r_k = residual(Y_k, x)
//   predict, f linear in the state (is_linear_in_state_v, e.g. the underwater model without
//   attitude-error states): x <- f(x);  P <- F P F' + Q, what the transform gives exactly
//   predict, f quadratic in the state (is_quadratic_in_state_v, e.g. the underwater model with
//   attitude-error states): the same plus the second-order term's closed form, which is what
//   the sigma points give (detail/quadratic_prediction.hpp)
//   predict, non-additive noise (augmented, n = N + W; the thesis' UKF localisation loop):
//     chi = sigma_points([x; 0], blkdiag(P, Qw));  Y_k = f(chi_k^x, u, chi_k^w, dt)
//     x <- mean_Wm(Y);  P <- sum_k Wc_k r_k r_k'
//   innovate: sigma points are drawn anew from the current (predicted) x, P, n = N, so the
//   spread includes Q and several updates after one predict each see the latest belief
//     Z_k = h(chi_k);  zhat = mean_Wm(Z);  dz_k = residual(Z_k, zhat),  dx_k = residual(chi_k, x)
//     S = sum Wc dz dz' + R;  P_xz = sum Wc dx dz';  nu = residual(z, zhat)
//   correct: K = P_xz S^-1 (S^-1 from its Cholesky factor);  x <- normalize(x + K nu);  P <- P - K S K'
// Means take angle components on the circle (weighted_mean). Every P the filter keeps has
// passed a Cholesky factorisation (the positive-definiteness check of its commit); the sigma
// points of P are drawn from that factor, so P is factorised once per step, not twice. A
// failed factorisation (the augmented P, S, or a new P not positive definite) returns
// NumericFailure and keeps the previous belief.
#include <cmath>
#include <cstdint>

#include "kfloc/filter/detail/belief.hpp"
#include "kfloc/filter/detail/checks.hpp"
#include "kfloc/filter/detail/linear_prediction.hpp"
#include "kfloc/filter/detail/quadratic_prediction.hpp"
#include "kfloc/filter/gating.hpp"
#include "kfloc/filter/innovation.hpp"
#include "kfloc/filter/traits.hpp"
#include "kfloc/filter/types.hpp"
#include "kfloc/filter/unscented.hpp"

namespace kfloc::filter {

template <class Process>
class Ukf : public detail::Belief<Process, true> {
  using Base = detail::Belief<Process, true>;
  using Base::P_;
  using Base::revision_;
  using Base::x_;

 public:
  static constexpr int N = Process::N;
  static constexpr int W = noise_dim_v<Process>;  // 0 for additive models
  static constexpr int NA = N + W;                // dimension of the prediction's transform
  using ProcessModel = Process;
  using StateType = State<N>;
  using CovarianceType = Covariance<N>;
  template <class Meas>
  using InnovationFor = Innovation<N, Meas::M>;

  explicit Ukf(const UnscentedParams& params = {}) : ut_state_(params), ut_predict_(params) {}

  const UnscentedTransform<N>& transform() const { return ut_state_; }
  const UnscentedTransform<NA>& prediction_transform() const { return ut_predict_; }

  PredictStatus predict(const Process& process, const typename Process::Input& u, double dt) {
    if (!std::isfinite(dt) || dt < 0.0) return PredictStatus::RejectedInvalid;
    if constexpr (is_linear_in_state_v<Process> && !has_noise_input_v<Process>) {
      // Exact for a linear f: the transform's mean and covariance are f(x) and F P F' + Q.
      StateType x;
      CovarianceType P;
      detail::additive_prediction(process, x_, P_, u, dt, x, P);
      return this->commit_lower(x, P) ? PredictStatus::Ok : PredictStatus::NumericFailure;
    }
    if constexpr (is_quadratic_in_state_v<Process> && !has_noise_input_v<Process>) {
      StateType x;
      CovarianceType P;
      detail::quadratic_prediction(process, ut_predict_, x_, P_, this->factor(), u, dt, x, P);
      return this->commit_lower(x, P) ? PredictStatus::Ok : PredictStatus::NumericFailure;
    }
    constexpr int K = 2 * NA + 1;
    SigmaPoints<NA> chi;
    Eigen::Matrix<double, N, K> Y;
    CovarianceType P;
    if constexpr (has_noise_input_v<Process>) {
      const Covariance<W> Qw = process.noise_covariance(x_, u, dt);
      if (!detail::all_finite(Qw)) return PredictStatus::RejectedInvalid;
      Vector<NA> xa;
      xa << x_, Noise<W>::Zero();
      Covariance<NA> Pa = Covariance<NA>::Zero();
      Pa.template topLeftCorner<N, N>() = P_;
      Pa.template bottomRightCorner<W, W>() = Qw;
      const auto normalize = [](Vector<NA> v) {
        v.template head<N>() = Process::normalize(v.template head<N>());
        return v;
      };
      if (!ut_predict_.sigma_points(xa, Pa, normalize, chi)) return PredictStatus::NumericFailure;
      for (int k = 0; k < K; ++k) {
        const StateType xk = chi.col(k).template head<N>();
        const Noise<W> wk = chi.col(k).template tail<W>();
        Y.col(k) = process.f(xk, u, wk, dt);
      }
      P.setZero();
    } else {
      ut_predict_.from_factor(x_, this->factor(), &Process::normalize, chi);
      for (int k = 0; k < K; ++k) Y.col(k) = process.f(StateType(chi.col(k)), u, dt);
      P = process.Q(x_, u, dt);
      detail::mirror_lower<N>(P);  // Q is read in its lower triangle, as in every prediction
    }
    if (!detail::all_finite(Y) || !detail::all_finite(P)) return PredictStatus::RejectedInvalid;
    const auto& wm = ut_predict_.mean_weights();
    const auto& wc = ut_predict_.covariance_weights();
    const StateType x = weighted_mean<Process>(Y, wm);
    for (int k = 0; k < K; ++k) {
      const StateType r = Process::residual(Y.col(k), x);
      P.noalias() += wc[k] * r * r.transpose();
    }
    // Finite points give a finite mean and covariance unless the sums overflow: commit checks.
    return this->commit_lower(x, P) ? PredictStatus::Ok : PredictStatus::NumericFailure;
  }

  template <class Meas>
  InnovationFor<Meas> innovate(const Meas& meas, const Vector<Meas::M>& z,
                               const Covariance<Meas::M>& R,
                               const ChiSquareGate<Meas::M>& gate =
                                   ChiSquareGate<Meas::M>::disabled()) const {
    static_assert(Meas::N == N, "measurement model is for a different state dimension");
    constexpr int M = Meas::M;
    constexpr int K = 2 * N + 1;
    InnovationFor<Meas> inn;
    inn.revision = revision_;
    inn.z = z;
    inn.R = R;
    if (!detail::all_finite(z) || !detail::all_finite(R)) {
      inn.status = InnovationStatus::RejectedInvalid;
      return inn;
    }
    SigmaPoints<N> chi;
    ut_state_.from_factor(x_, this->factor(), &Process::normalize, chi);
    Eigen::Matrix<double, M, K> Z;
    for (int k = 0; k < K; ++k) Z.col(k) = meas.h(StateType(chi.col(k)));
    const auto& wm = ut_state_.mean_weights();
    const auto& wc = ut_state_.covariance_weights();
    inn.zhat = weighted_mean<Meas>(Z, wm);
    inn.S = R;
    inn.cross_covariance.setZero();
    for (int k = 0; k < K; ++k) {
      const Vector<M> dz = Meas::residual(Z.col(k), inn.zhat);
      const StateType dx = Process::residual(chi.col(k), x_);
      inn.S.noalias() += wc[k] * dz * dz.transpose();
      inn.cross_covariance.noalias() += wc[k] * dx * dz.transpose();
    }
    inn.nu = Meas::residual(z, inn.zhat);
    detail::finish_innovation(inn, gate.threshold());
    return inn;
  }

  template <int M>
  UpdateStatus correct(const Innovation<N, M>& inn) {
    if (!inn.valid()) return detail::to_update_status(inn);
    if (inn.revision != revision_) return UpdateStatus::RejectedStale;
    const Jacobian<N, M> Kg = inn.cross_covariance * inn.S_inverse;  // K = P_xz S^-1
    const StateType x = x_ + Kg * inn.nu;
    CovarianceType P = P_;
    P.noalias() -= Kg * inn.S * Kg.transpose();
    return this->commit(x, P) ? UpdateStatus::Fused : UpdateStatus::NumericFailure;
  }

  template <class Meas>
  UpdateStatus update(const Meas& meas, const Vector<Meas::M>& z, const Covariance<Meas::M>& R,
                      const ChiSquareGate<Meas::M>& gate = ChiSquareGate<Meas::M>::disabled()) {
    const auto inn = innovate(meas, z, R, gate);
    if (!inn.valid()) return detail::to_update_status(inn);
    if (!inn.passes_gate()) return UpdateStatus::RejectedGate;
    return correct(inn);
  }

 private:
  UnscentedTransform<N> ut_state_;     // update: sigma points of the predicted belief
  UnscentedTransform<NA> ut_predict_;  // prediction: of the (possibly augmented) belief
};

}  // namespace kfloc::filter

#pragma once
// Extended Kalman filter over a process model type (see model_base.hpp for the concepts).
//
//   Ekf<Process> ekf;
//   ekf.initialize(x0, P0);                              // false (and unchanged) if invalid
//   ekf.predict(process, u, dt);                         // PredictStatus
//   auto inn = ekf.innovate(meas, z, R, gate);           // Innovation<N, M>, before correction
//   if (inn.passes_gate()) ekf.correct(inn);             // UpdateStatus
//   ekf.update(meas, z, R, gate);                        // innovate + gate + correct
//
// Equations (x state, P covariance):
//   predict, additive noise:      x <- f(x,u,dt);      P <- F P F' + Q
//   predict, non-additive noise:  x <- f(x,u,0,dt);    P <- F P F' + G Qw G'
//   innovate:  zhat = h(x);  nu = residual(z, zhat);  S = H P H' + R;  nis = nu' S^-1 nu
//   correct:   K = P H' S^-1 (S^-1 from its Cholesky factor);  x <- normalize(x + K nu)
//              Joseph (default):  P <- (I - K H) P (I - K H)' + K R K'   (positive
//                                 semidefinite for any gain K: an error in K cannot make P
//                                 indefinite, and enters P only to second order)
//              Standard:          P <- (I - K H) P                         (cheaper)
//              both in O(N^2 M): with C = P H', (I - K H) P = P - K C'.
// P is symmetrised after every step and checked for positive definiteness; a step that would
// make x or P non-finite or P indefinite is refused and leaves the filter untouched.
// The filter holds only fixed-size members: copying it is a complete snapshot, and no step
// allocates. Ukf<Process> has the same interface, so an engine can be templated on the filter.
#include <cstdint>
#include <cmath>
#include <limits>

#include "kfloc/filter/detail/belief.hpp"
#include "kfloc/filter/detail/checks.hpp"
#include "kfloc/filter/detail/linear_prediction.hpp"
#include "kfloc/filter/gating.hpp"
#include "kfloc/filter/innovation.hpp"
#include "kfloc/filter/traits.hpp"
#include "kfloc/filter/types.hpp"

namespace kfloc::filter {

template <class Process>
class Ekf : public detail::Belief<Process, false> {
  using Base = detail::Belief<Process, false>;
  using Base::P_;
  using Base::revision_;
  using Base::x_;

 public:
  static constexpr int N = Process::N;
  using ProcessModel = Process;
  using StateType = State<N>;
  using CovarianceType = Covariance<N>;
  template <class Meas>
  using InnovationFor = Innovation<N, Meas::M>;

  // initialize(x0, P0), state(), covariance(), revision(): see detail/belief.hpp.

  explicit Ekf(CovarianceUpdate update = CovarianceUpdate::Joseph) : update_(update) {}

  CovarianceUpdate covariance_update() const { return update_; }

  PredictStatus predict(const Process& process, const typename Process::Input& u, double dt) {
    if (!std::isfinite(dt) || dt < 0.0) return PredictStatus::RejectedInvalid;
    StateType x;
    CovarianceType P;
    if constexpr (has_noise_input_v<Process>) {
      constexpr int W = Process::W;
      detail::propagate_covariance(process, x_, P_, u, dt, P);
      x = process.f(x_, u, Noise<W>::Zero(), dt);
      const Jacobian<N, W> G = process.G(x_, u, dt);
      const Covariance<W> Qw = process.noise_covariance(x_, u, dt);
      P.noalias() += G * Qw * G.transpose();
    } else {
      detail::additive_prediction(process, x_, P_, u, dt, x, P);
    }
    if (this->commit_lower(x, P)) return PredictStatus::Ok;
    // A refused prediction: invalid when it is not finite, else P was not positive definite.
    // The commit's test covers finiteness (of P's lower triangle, which the commit has
    // mirrored into the upper one); this check, to tell the two apart, is paid only on a
    // refusal, which is rare.
    return detail::all_finite(x) && detail::all_finite(P) ? PredictStatus::NumericFailure
                                                         : PredictStatus::RejectedInvalid;
  }

  template <class Meas>
  InnovationFor<Meas> innovate(const Meas& meas, const Vector<Meas::M>& z,
                               const Covariance<Meas::M>& R,
                               const ChiSquareGate<Meas::M>& gate =
                                   ChiSquareGate<Meas::M>::disabled()) const {
    static_assert(Meas::N == N, "measurement model is for a different state dimension");
    InnovationFor<Meas> inn;
    inn.revision = revision_;
    inn.z = z;
    inn.R = R;
    if (!detail::all_finite(z) || !detail::all_finite(R)) {
      inn.status = InnovationStatus::RejectedInvalid;
      return inn;
    }
    inn.zhat = meas.h(x_);
    inn.nu = Meas::residual(z, inn.zhat);
    inn.H = meas.H(x_);
    inn.cross_covariance.noalias() = P_ * inn.H.transpose();
    inn.S.noalias() = inn.H * inn.cross_covariance;
    inn.S += R;
    detail::finish_innovation(inn, gate.threshold());
    return inn;
  }

  // Applies an innovation from innovate() on this filter's current state; does not look at the
  // gate (the caller decided). Refuses an innovation computed before the last state change.
  template <int M>
  UpdateStatus correct(const Innovation<N, M>& inn) {
    if (!inn.valid()) return detail::to_update_status(inn);
    if (inn.revision != revision_) return UpdateStatus::RejectedStale;
    const Jacobian<N, M> K = inn.cross_covariance * inn.S_inverse;  // K = P H' S^-1
    const StateType x = x_ + K * inn.nu;
    // C = P H'. (I - K H) P = P - K C'; every product below is N x M or M x M, so the update
    // costs O(N^2 M) instead of the O(N^3) of forming I - K H. The new P is formed in its lower
    // triangle, which the commit reads and mirrors (as a prediction's), except where a later
    // product needs all of it.
    CovarianceType P = P_;
    if (update_ == CovarianceUpdate::Joseph) {
      // ((I - K H) P)(I - K H)' + K R K' = B - (B H') K' + K R K',  B = (I - K H) P: B H'
      // needs all of B.
      P.noalias() -= K * inn.cross_covariance.transpose();
      const Jacobian<N, M> BHt = P * inn.H.transpose();
      const Jacobian<N, M> KR = K * inn.R;
      detail::add_lower_product(P, -1.0, BHt, K);
      detail::add_lower_product(P, 1.0, KR, K);
    } else {
      detail::add_lower_product(P, -1.0, K, inn.cross_covariance);
    }
    return this->commit_lower(x, P) ? UpdateStatus::Fused : UpdateStatus::NumericFailure;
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
  CovarianceUpdate update_;
};

}  // namespace kfloc::filter

#pragma once
// The floor a filter step can reach: the same model's EKF and UKF step written as bare
// fixed-size Eigen, with no guards (no finiteness or positive-definiteness checks, no gate, no
// innovation record, no Joseph form, no symmetrisation). kfloc's filters are timed against
// these in one binary (step_vs_bare_bench.cpp), so the ratio is what the guarantees cost.
// Same arithmetic as the filters otherwise (angle-aware residuals and means), so both give the
// same estimates on well-conditioned data; the benchmark checks that before it times.
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "kfloc/filter/detail/quadratic_prediction.hpp"
#include "kfloc/filter/traits.hpp"
#include "kfloc/filter/types.hpp"
#include "kfloc/filter/unscented.hpp"

namespace kfloc::bench {

using filter::Covariance;
using filter::Jacobian;
using filter::State;
using filter::Vector;

// x = f(x); P = F P F' + Q (or + G Qw G').
template <class Process>
void bare_linearised_predict(const Process& process, const typename Process::Input& u, double dt,
                             State<Process::N>& x, Covariance<Process::N>& P) {
  constexpr int N = Process::N;
  const Jacobian<N, N> F = process.F(x, u, dt);
  Covariance<N> Pn;
  Pn.noalias() = F * P * F.transpose();
  if constexpr (filter::has_noise_input_v<Process>) {
    constexpr int W = Process::W;
    const Jacobian<N, W> G = process.G(x, u, dt);
    Pn.noalias() += G * process.noise_covariance(x, u, dt) * G.transpose();
    x = process.f(x, u, filter::Noise<W>::Zero(), dt);
  } else {
    Pn += process.Q(x, u, dt);
    x = process.f(x, u, dt);
  }
  P = Pn;
}

// The prediction above;  K = P H' S^-1;  x += K nu;  P -= K H P.
template <class Process>
struct BareEkf {
  static constexpr int N = Process::N;
  State<N> x;
  Covariance<N> P;

  void predict(const Process& process, const typename Process::Input& u, double dt) {
    bare_linearised_predict(process, u, dt, x, P);
  }

  template <class Meas>
  void update(const Meas& meas, const Vector<Meas::M>& z, const Covariance<Meas::M>& R) {
    constexpr int M = Meas::M;
    const Jacobian<M, N> H = meas.H(x);
    const Jacobian<N, M> PHt = P * H.transpose();
    const Covariance<M> S = H * PHt + R;
    const Jacobian<N, M> K = PHt * S.inverse();
    x = Process::normalize(x + K * Meas::residual(z, meas.h(x)));
    P.noalias() -= K * PHt.transpose();
  }
};

// Scaled unscented transform with the filters' weights; the augmented loop for models with
// non-additive noise, the prediction through F for models linear in the state, and the closed
// form for models quadratic in it, as Ukf does.
template <class Process>
struct BareUkf {
  static constexpr int N = Process::N;
  static constexpr int W = filter::noise_dim_v<Process>;
  static constexpr int NA = N + W;
  State<N> x;
  Covariance<N> P;
  filter::UnscentedTransform<N> ut{};
  filter::UnscentedTransform<NA> ut_predict{};

  template <int n>
  static void sigma_points(const filter::UnscentedTransform<n>& ut, const Vector<n>& mean,
                           const Covariance<n>& cov, filter::SigmaPoints<n>& chi) {
    const Covariance<n> L = cov.llt().matrixL();
    chi.col(0) = mean;
    for (int i = 0; i < n; ++i) {
      chi.col(1 + i) = mean + ut.gamma() * L.col(i);
      chi.col(1 + n + i) = mean - ut.gamma() * L.col(i);
    }
  }

  void predict(const Process& process, const typename Process::Input& u, double dt) {
    if constexpr (filter::is_linear_in_state_v<Process> && W == 0) {
      // As Ukf: the transform of a linear f is exact, so both predict through F.
      bare_linearised_predict(process, u, dt, x, P);
      return;
    }
    if constexpr (filter::is_quadratic_in_state_v<Process> && W == 0) {
      // As Ukf: through F, and the second-order term's closed form from P's factor.
      constexpr int R = filter::detail::second_order_rows_v<Process>;
      const Covariance<N> L = P.llt().matrixL();
      Vector<R> m;
      Covariance<R> C;
      filter::detail::second_order_moments(process, ut_predict, L, u, dt, m, C);
      bare_linearised_predict(process, u, dt, x, P);
      x.template head<R>() += m;
      P.template topLeftCorner<R, R>() += C;
      return;
    }
    constexpr int K = 2 * NA + 1;
    filter::SigmaPoints<NA> chi;
    Eigen::Matrix<double, N, K> Y;
    Covariance<N> Pn;
    if constexpr (W > 0) {
      Vector<NA> xa = Vector<NA>::Zero();
      xa.template head<N>() = x;
      Covariance<NA> Pa = Covariance<NA>::Zero();
      Pa.template topLeftCorner<N, N>() = P;
      Pa.template bottomRightCorner<W, W>() = process.noise_covariance(x, u, dt);
      sigma_points(ut_predict, xa, Pa, chi);
      for (int k = 0; k < K; ++k) {
        Y.col(k) = process.f(Process::normalize(chi.col(k).template head<N>()), u,
                             chi.col(k).template tail<W>(), dt);
      }
      Pn.setZero();
    } else {
      sigma_points(ut_predict, x, P, chi);
      for (int k = 0; k < K; ++k) Y.col(k) = process.f(Process::normalize(chi.col(k)), u, dt);
      Pn = process.Q(x, u, dt);
    }
    x = filter::weighted_mean<Process>(Y, ut_predict.mean_weights());
    for (int k = 0; k < K; ++k) {
      const State<N> r = Process::residual(Y.col(k), x);
      Pn.noalias() += ut_predict.covariance_weights()[k] * r * r.transpose();
    }
    P = Pn;
  }

  template <class Meas>
  void update(const Meas& meas, const Vector<Meas::M>& z, const Covariance<Meas::M>& R) {
    constexpr int M = Meas::M;
    constexpr int K = 2 * N + 1;
    filter::SigmaPoints<N> chi;
    sigma_points(ut, x, P, chi);
    Eigen::Matrix<double, M, K> Z;
    for (int k = 0; k < K; ++k) Z.col(k) = meas.h(Process::normalize(chi.col(k)));
    const Vector<M> zhat = filter::weighted_mean<Meas>(Z, ut.mean_weights());
    Covariance<M> S = R;
    Jacobian<N, M> Pxz = Jacobian<N, M>::Zero();
    for (int k = 0; k < K; ++k) {
      const Vector<M> dz = Meas::residual(Z.col(k), zhat);
      const State<N> dx = Process::residual(chi.col(k), x);
      S.noalias() += ut.covariance_weights()[k] * dz * dz.transpose();
      Pxz.noalias() += ut.covariance_weights()[k] * dx * dz.transpose();
    }
    const Jacobian<N, M> Kg = Pxz * S.inverse();
    x = Process::normalize(x + Kg * Meas::residual(z, zhat));
    P.noalias() -= Kg * S * Kg.transpose();
  }
};

}  // namespace kfloc::bench

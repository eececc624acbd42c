#pragma once
// The unscented prediction of an additive-noise model that is quadratic in the state, in
// closed form (is_quadratic_in_state_v: f(x + d) = f(x) + F d + B(d, d), B independent of x,
// e.g. the underwater model with attitude-error states, whose R(y - e) v multiplies e by v).
//
// The sigma points are x and x +- gamma L_i (P = L L'), so every image is known without
// evaluating f:
//   Y_0 = f(x),   Y_+-i = f(x) +- gamma F L_i + c b_i,   b_i = B(L_i, L_i),  c = gamma^2.
// With the scaled transform's weights (2 Wm_i c = 2 Wc_i c = 1 for i >= 1, sum Wm = 1):
//   mean = f(x) + m,   m = sum_i b_i
//   cov  = F P F' + Q + Wc_0 m m' + sum_i 2 Wc_i (c b_i - m)(c b_i - m)'
// (the pair +-i adds 2 Wc_i (gamma^2 F L_i L_i' F' + (c b_i - m)(c b_i - m)'): the terms odd
// in gamma cancel). B has values only in its leading rows (the underwater model's position),
// so the correction is a small block on top of the EKF's F P F' + Q: N evaluations of B and
// R x R outer products instead of 2N + 1 evaluations of f and N x N outer products. It is the
// transform's own result, not an approximation of it: the two differ by rounding (test:
// filters_test, QuadraticExactness).
#include <array>
#include <utility>

#include "kfloc/filter/detail/linear_prediction.hpp"
#include "kfloc/filter/traits.hpp"
#include "kfloc/filter/types.hpp"
#include "kfloc/filter/unscented.hpp"

namespace kfloc::filter::detail {

// What the second-order term adds to the linearisation's mean and covariance: m (to the
// leading R rows of f(x)) and C (to the leading R x R block of F P F' + Q), from the factor L
// of P = L L'.
template <class Process, int R>
void second_order_moments(const Process& process, const UnscentedTransform<Process::N>& ut,
                          const Covariance<Process::N>& L, const typename Process::Input& u,
                          double dt, Vector<R>& m, Covariance<R>& C) {
  constexpr int N = Process::N;
  static_assert(is_quadratic_in_state_v<Process> && !has_noise_input_v<Process>);
  static_assert(!has_angle_component<Process>(),
                "the closed form needs plain sums: no circular means, no wrapped residuals");
  std::array<Vector<R>, N> b;
  m.setZero();
  for (int i = 0; i < N; ++i) {
    b[static_cast<std::size_t>(i)] = process.second_order(State<N>(L.col(i)), u, dt);
    m += b[static_cast<std::size_t>(i)];
  }
  const double c = ut.gamma() * ut.gamma();
  const auto& wc = ut.covariance_weights();
  C.noalias() = wc[0] * m * m.transpose();
  for (int i = 0; i < N; ++i) {
    const Vector<R> r = c * b[static_cast<std::size_t>(i)] - m;
    C.noalias() += (wc[1 + i] + wc[1 + N + i]) * r * r.transpose();
  }
}

// The rows second_order() returns.
template <class Process>
inline constexpr int second_order_rows_v =
    decltype(std::declval<const Process&>().second_order(
        std::declval<const State<Process::N>&>(), std::declval<const typename Process::Input&>(),
        0.0))::RowsAtCompileTime;

// (x, P = L L') -> (x_out, P_out) as the unscented transform `ut` of the model gives them.
template <class Process>
void quadratic_prediction(const Process& process, const UnscentedTransform<Process::N>& ut,
                          const State<Process::N>& x, const Covariance<Process::N>& P,
                          const Covariance<Process::N>& L, const typename Process::Input& u,
                          double dt, State<Process::N>& x_out, Covariance<Process::N>& P_out) {
  constexpr int R = second_order_rows_v<Process>;
  static_assert(R > 0 && R <= Process::N, "second_order returns the leading rows of B(d, d)");
  Vector<R> m;
  Covariance<R> C;
  second_order_moments(process, ut, L, u, dt, m, C);
  additive_prediction(process, x, P, u, dt, x_out, P_out);
  x_out.template head<R>() += m;
  P_out.template topLeftCorner<R, R>() += C;
}

}  // namespace kfloc::filter::detail

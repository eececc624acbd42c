#pragma once
// The prediction of an additive-noise model through its Jacobian: x <- f(x, u, dt) and
// P <- F P F' + Q. The EKF's prediction; and the UKF's when the model is linear in the state
// (is_linear_in_state_v): the unscented transform of a linear map is exact, its mean f(x) and
// its covariance F P F' + Q for any weights (Sarkka, Bayesian Filtering and Smoothing, 2013,
// sec. 5.5), so there the 2N + 1 sigma points would cost 2N + 1 evaluations of f and an
// N x N outer product each, and add only rounding.
#include "kfloc/filter/traits.hpp"
#include "kfloc/filter/types.hpp"

namespace kfloc::filter::detail {

// The lower triangle of out = F P F' (the prediction's commit reads only that one: its upper
// triangle is left unspecified): the model's own propagation when it has one (it knows the
// structure of F, e.g. the identity blocks of a constant-velocity model, and may skip work
// that only the upper triangle needs), else the dense product, as coefficient-wise loops
// (lazyProduct) so that Eigen does not take its large-matrix path (packing, blocking) for
// N x N products above its size threshold.
template <class Process>
void propagate_covariance(const Process& process, const State<Process::N>& x,
                          const Covariance<Process::N>& P, const typename Process::Input& u,
                          double dt, Covariance<Process::N>& out) {
  constexpr int N = Process::N;
  if constexpr (has_covariance_propagation_v<Process>) {
    process.propagate_covariance(x, P, u, dt, out);
  } else {
    const Jacobian<N, N> F = process.F(x, u, dt);
    const Jacobian<N, N> FP = F.lazyProduct(P);
    out.noalias() = FP.lazyProduct(F.transpose());
  }
}

// (x, P) -> (x_out, P_out) for an additive-noise model (no non-finite check: the caller's);
// P_out's lower triangle is the prediction (see propagate_covariance).
template <class Process>
void additive_prediction(const Process& process, const State<Process::N>& x,
                         const Covariance<Process::N>& P, const typename Process::Input& u,
                         double dt, State<Process::N>& x_out, Covariance<Process::N>& P_out) {
  static_assert(!has_noise_input_v<Process>, "for additive process noise only");
  propagate_covariance(process, x, P, u, dt, P_out);
  x_out = process.f(x, u, dt);
  P_out += process.Q(x, u, dt);
}

}  // namespace kfloc::filter::detail

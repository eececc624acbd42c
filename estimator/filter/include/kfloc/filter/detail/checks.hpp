#pragma once
// Numerical guards shared by the filters: finiteness, symmetry, positive definiteness.
#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace kfloc::filter::detail {

template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  // allFinite() is false for NaN and +-Inf; checked before any Cholesky because Eigen's LLT
  // lets NaN pivots through (NaN <= 0 is false).
  return m.allFinite();
}

// P <- (P + P^T) / 2: removes the asymmetry that rounding adds in every product.
template <int N>
void symmetrize(Eigen::Matrix<double, N, N>& P) {
  for (int i = 0; i < N; ++i) {
    for (int j = i + 1; j < N; ++j) {
      const double s = 0.5 * (P(i, j) + P(j, i));
      P(i, j) = s;
      P(j, i) = s;
    }
  }
}

// True when P is finite and its Cholesky factorisation succeeds (P symmetric PD up to the
// factorisation's test; LLT reads only the lower triangle, so symmetrise first).
template <int N>
bool is_positive_definite(const Eigen::Matrix<double, N, N>& P) {
  if (!all_finite(P)) return false;
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(P);
  return llt.info() == Eigen::Success;
}

}  // namespace kfloc::filter::detail

#pragma once
// Numerical guards shared by the filters: finiteness, symmetry, positive definiteness.
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace kfloc::filter::detail {

// False for a NaN or +-Inf anywhere in m; checked before any Cholesky because Eigen's LLT lets
// NaN pivots through (NaN <= 0 is false). x * 0 is +-0 for a finite x and NaN for NaN or
// +-Inf, and a sum with a NaN in it is NaN: so the sum of m * 0 is NaN exactly when
// allFinite() is false, in one vectorised pass without the branch per coefficient of
// allFinite() (a third of its time on an 11 x 11 P).
template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return !std::isnan((m.derived().array() * 0.0).sum());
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

// The pivots of P = L1 D L1' (L1 unit lower, D = diag(d)) of a symmetric P (its lower triangle
// is read), L1 written below the diagonal of `L1`; false, leaving the rest unspecified, at the
// first pivot that is not finite and > 0: when P is not positive definite, and when an element
// of its lower triangle is NaN or +-Inf. (Every element (i, j) of it enters pivot i: a
// non-finite P(j, j) makes pivot j so; a non-finite P(i, j), i > j, makes L1(i, j) so, and pivot
// i = P(i, i) - sum_k L1(i, k)^2 d_k then NaN or -Inf. The bound on the pivot is what closes
// the only gap, a +Inf on the diagonal; on a finite P no pivot is +Inf, as the pivot is P(j, j)
// less a sum of non-negative terms, so the verdict there is that of the test `> 0` alone.) The
// filters' commits therefore do not check P's finiteness before it. This is the
// positive-definiteness test of every filter step, so it is written for speed: the loops run
// over a compile-time N, unrolled by the pragmas (GCC does not unroll nested loops at -O2 on
// its own; unrolled, the independent sums of a column overlap instead of waiting for each
// other: 1.6-1.9x faster at N = 6..14, the same operations in the same order, so the same
// bits), and LDL' puts one division and no square root on the chain from pivot to pivot.
template <int N>
bool ldl_lower(const Eigen::Matrix<double, N, N>& P, Eigen::Matrix<double, N, N>& L1, double (&d)[N]) {
  double w[N];  // w_k = L1(j, k) d_k for the current row j
#pragma GCC unroll 16
  for (int j = 0; j < N; ++j) {
    double dj = P(j, j);
#pragma GCC unroll 16
    for (int k = 0; k < j; ++k) {
      w[k] = L1(j, k) * d[k];
      dj -= L1(j, k) * w[k];
    }
    if (!(dj > 0.0 && dj < std::numeric_limits<double>::infinity())) return false;
    d[j] = dj;
    const double inv = 1.0 / dj;
#pragma GCC unroll 16
    for (int i = j + 1; i < N; ++i) {
      double s = P(i, j);
#pragma GCC unroll 16
      for (int k = 0; k < j; ++k) s -= L1(i, k) * w[k];
      L1(i, j) = s * inv;
    }
  }
  return true;
}

// Lower Cholesky factor L of a symmetric P = L L' (its lower triangle is read); false, leaving L
// unspecified, when P is not positive definite or its lower triangle not finite (ldl_lower's
// test). The N square roots of L = L1 sqrt(D) are independent of each other and come after
// the pivot chain.
template <int N>
bool cholesky_lower(const Eigen::Matrix<double, N, N>& P, Eigen::Matrix<double, N, N>& L) {
  double d[N];
  if (!ldl_lower<N>(P, L, d)) return false;
  for (int j = 0; j < N; ++j) {
    const double sj = std::sqrt(d[j]);
    L(j, j) = sj;
    for (int i = j + 1; i < N; ++i) {
      L(i, j) *= sj;
      L(j, i) = 0.0;
    }
  }
  return true;
}

// Whether a symmetric P is finite and positive definite: the test of cholesky_lower (the same
// pivots, so the same verdict) without forming L, for a filter that does not keep the factor.
template <int N>
bool positive_definite_lower(const Eigen::Matrix<double, N, N>& P) {
  Eigen::Matrix<double, N, N> L1;
  double d[N];
  return ldl_lower<N>(P, L1, d);
}

// True when P is finite and its Cholesky factorisation succeeds (P symmetric PD up to the
// factorisation's test; only the lower triangle is read, so symmetrise first).
template <int N>
bool is_positive_definite(const Eigen::Matrix<double, N, N>& P) {
  if (!all_finite(P)) return false;
  Eigen::Matrix<double, N, N> L;
  return cholesky_lower<N>(P, L);
}

}  // namespace kfloc::filter::detail

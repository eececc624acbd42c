#pragma once
// The lower triangle of a symmetric matrix, where the filters form a step's covariance when
// the step can skip the other one (the commit reads the lower triangle, then mirrors it:
// detail/belief.hpp, commit_lower), as LAPACK's uplo = 'L' routines read one triangle.
#include <Eigen/Core>

namespace kfloc::filter::detail {

// P's upper triangle <- its lower. Copies, no arithmetic, so the lower triangle keeps its
// bits. Unrolled (see ldl_lower in checks.hpp), it is a load and a store per element; the
// loops cost three times that in index arithmetic at N = 14.
template <int N>
void mirror_lower(Eigen::Matrix<double, N, N>& P) {
#pragma GCC unroll 16
  for (int j = 0; j < N; ++j) {
#pragma GCC unroll 16
    for (int i = j + 1; i < N; ++i) P(j, i) = P(i, j);
  }
}

// The lower triangle of P += sign A B' (A and B N x M, sign +1 or -1): half of the outer
// product's work. Each element is P(i, j) + sign (A(i, 0) B(j, 0) + ... + A(i, M-1) B(j, M-1)),
// the sum left to right; for M = 1 that is the element Eigen's outer product computes.
// Unrolled as mirror_lower.
template <int N, int M>
void add_lower_product(Eigen::Matrix<double, N, N>& P, double sign,
                       const Eigen::Matrix<double, N, M>& A, const Eigen::Matrix<double, N, M>& B) {
#pragma GCC unroll 16
  for (int j = 0; j < N; ++j) {
    double b[M];
    for (int m = 0; m < M; ++m) b[m] = sign * B(j, m);
#pragma GCC unroll 16
    for (int i = j; i < N; ++i) {
      double s = A(i, 0) * b[0];
      for (int m = 1; m < M; ++m) s += A(i, m) * b[m];
      P(i, j) += s;
    }
  }
}

}  // namespace kfloc::filter::detail

#pragma once
// Vocabulary of the filter core (after mherb/kalman): fixed-size Eigen types only, so that a
// filter is a plain value (copyable for snapshots) and a step never touches the heap.
//
//   State<N>        column vector of the state
//   Covariance<N>   N x N symmetric positive definite matrix
//   Jacobian<R, C>  R x C matrix of partial derivatives (d rows / d columns)
//   Vector<M>       generic column vector (measurements, residuals)
//   Noise<W>        a process-noise sample for models with non-additive noise
#include <Eigen/Core>

namespace kfloc::filter {

template <int N>
using Vector = Eigen::Matrix<double, N, 1>;
template <int N>
using State = Vector<N>;
template <int N>
using Covariance = Eigen::Matrix<double, N, N>;
template <int Rows, int Cols>
using Jacobian = Eigen::Matrix<double, Rows, Cols>;
template <int W>
using Noise = Vector<W>;

}  // namespace kfloc::filter

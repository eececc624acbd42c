#pragma once
// dst = src for a fixed-size Eigen matrix (the same bits), done the faster way for its size.
// Eigen assigns a matrix too large to unroll (14 x 14) in a packet loop whose stores GCC must
// assume to alias the loop's own pointers (the SSE/AVX packet types are may_alias), so at -O2
// it reloads two pointers after every 16-byte store: a 14 x 14 `dst = src` takes 3.3x the
// time of a memcpy on the idle machine (bench/filter_bench.cpp, CovarianceAssign /
// CovarianceCopyFixed; docs/benchmarks.md). Small matrices Eigen unrolls into plain moves, as
// fast as the memcpy call or faster (at 6 x 6 on a loaded machine); at 11 x 11 the two cost
// about the same. Copy-construction does not pay the loop (a plain struct copy);
// assigning the belief and its snapshots does, on every step.
#include <cstring>

#include <Eigen/Core>

namespace kfloc::filter {

template <class Scalar, int Rows, int Cols, int Options>
void copy_fixed(Eigen::Matrix<Scalar, Rows, Cols, Options>& dst,
                const Eigen::Matrix<Scalar, Rows, Cols, Options>& src) {
  static_assert(Rows != Eigen::Dynamic && Cols != Eigen::Dynamic, "fixed-size matrices only");
  constexpr std::size_t bytes = sizeof(Scalar) * Rows * Cols;
  if constexpr (bytes <= 121 * sizeof(double)) {  // up to 11 x 11 doubles: unrolled moves
    dst = src;
  } else if (&dst != &src) {
    std::memcpy(dst.data(), src.data(), bytes);
  }
}

}  // namespace kfloc::filter

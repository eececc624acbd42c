#pragma once
// Sample statistics and the tolerances that go with them. For N independent draws of a
// quantity with standard deviation sigma:
//   standard error of the mean          sigma / sqrt(N)
//   standard error of the variance      sigma^2 sqrt(2 / (N - 1))      (normal data)
//   standard error of a rate p          sqrt(p (1 - p) / N)            (binomial)
// Tests accept within kZ = 5 standard errors: with fixed seeds they are deterministic,
// and 5 sigma keeps them true for any seed (a 1-in-3.5-million miss).

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace kfloc::test {

constexpr double kZ = 5.0;

inline double mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

inline double variance(const std::vector<double>& x) {
  const double m = mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

inline double mean_tolerance(double sigma, std::size_t n) {
  return kZ * sigma / std::sqrt(static_cast<double>(n));
}
inline double variance_tolerance(double var, std::size_t n) {
  return kZ * var * std::sqrt(2.0 / static_cast<double>(n - 1));
}
inline double rate_tolerance(double p, std::size_t n) {
  return kZ * std::sqrt(p * (1.0 - p) / static_cast<double>(n));
}

// Sample covariance of the rows of `samples` (N x n).
inline Eigen::MatrixXd covariance(const Eigen::MatrixXd& samples) {
  const Eigen::RowVectorXd m = samples.colwise().mean();
  const Eigen::MatrixXd centred = samples.rowwise() - m;
  return centred.transpose() * centred / static_cast<double>(samples.rows() - 1);
}

}  // namespace kfloc::test

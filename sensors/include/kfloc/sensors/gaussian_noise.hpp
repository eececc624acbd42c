#pragma once
// White Gaussian noise with a full covariance: n = L z, z ~ N(0, I), L L^T = Sigma.
// L is the Cholesky factor when Sigma is positive definite; a semi-definite Sigma (a
// channel without noise, or perfectly correlated channels) uses the symmetric square
// root V sqrt(D) of its eigen-decomposition instead, which has the same covariance.

#include <Eigen/Dense>

#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

class GaussianNoise {
 public:
  explicit GaussianNoise(const Eigen::MatrixXd& covariance);

  // One draw: n standard normals from `rng`, always (keeps streams aligned).
  Eigen::VectorXd sample(Rng& rng) const;
  const Eigen::MatrixXd& factor() const { return factor_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }

 private:
  Eigen::MatrixXd covariance_;
  Eigen::MatrixXd factor_;
};

}  // namespace kfloc::sensors

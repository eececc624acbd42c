#include "kfloc/sensors/gaussian_noise.hpp"

#include <stdexcept>

namespace kfloc::sensors {

GaussianNoise::GaussianNoise(const Eigen::MatrixXd& covariance) : covariance_(covariance) {
  if (covariance.rows() != covariance.cols()) {
    throw std::invalid_argument("noise covariance must be square");
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() == Eigen::Success) {
    factor_ = llt.matrixL();
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance);
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() < -1e-12) {
    throw std::invalid_argument("noise covariance must be positive semi-definite");
  }
  factor_ = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

Eigen::VectorXd GaussianNoise::sample(Rng& rng) const {
  Eigen::VectorXd z(covariance_.rows());
  for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = standard_normal(rng);
  return factor_ * z;
}

}  // namespace kfloc::sensors

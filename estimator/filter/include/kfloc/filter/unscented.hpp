#pragma once
// Scaled unscented transform (Julier 2002; Van der Merwe 2004, sigma points and weights as in
// FilterPy's MerweScaledSigmaPoints).
//
// For dimension n and parameters alpha, beta, kappa:
//   lambda = alpha^2 (n + kappa) - n,          gamma = sqrt(n + lambda)
//   Wm_0 = lambda / (n + lambda),              Wc_0 = Wm_0 + 1 - alpha^2 + beta
//   Wm_i = Wc_i = 1 / (2 (n + lambda)),        i = 1 .. 2n
//   chi_0 = x,  chi_i = x + gamma L_i,  chi_{n+i} = x - gamma L_i   (L lower Cholesky factor
//   of P, L_i its i-th column, P = L L')
// Angle components are normalised after the offset; the mean of a set of points takes angle
// components as a circular mean atan2(sum Wm_i sin a_i, sum Wm_i cos a_i).
//
// A failed Cholesky (P not positive definite) is reported by sigma_points() returning false;
// nothing here asserts, throws or allocates after construction.
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "kfloc/filter/detail/checks.hpp"
#include "kfloc/filter/types.hpp"

namespace kfloc::filter {

struct UnscentedParams {
  double alpha = 1.0;  // spread of the sigma points around the mean (0 < alpha <= 1)
  double beta = 2.0;   // prior knowledge of the distribution (2 is optimal for Gaussians)
  double kappa = 0.0;  // secondary scaling
};

template <int Dim>
using SigmaPoints = Eigen::Matrix<double, Dim, 2 * Dim + 1>;

template <int n>
class UnscentedTransform {
 public:
  static constexpr int kPoints = 2 * n + 1;
  using Weights = Eigen::Matrix<double, kPoints, 1>;

  // Throws std::invalid_argument for parameters that give no valid transform
  // (alpha <= 0, n + lambda <= 0, non-finite values): a configuration error.
  explicit UnscentedTransform(const UnscentedParams& p = {}) : params_(p) {
    if (!(std::isfinite(p.alpha) && std::isfinite(p.beta) && std::isfinite(p.kappa)) ||
        p.alpha <= 0.0) {
      throw std::invalid_argument("unscented transform: alpha must be > 0 and all finite");
    }
    lambda_ = p.alpha * p.alpha * (n + p.kappa) - n;
    const double c = n + lambda_;
    if (!(c > 0.0)) {
      throw std::invalid_argument("unscented transform: n + lambda = alpha^2 (n + kappa) "
                                  "must be > 0");
    }
    gamma_ = std::sqrt(c);
    wm_.setConstant(1.0 / (2.0 * c));
    wc_ = wm_;
    wm_[0] = lambda_ / c;
    wc_[0] = wm_[0] + 1.0 - p.alpha * p.alpha + p.beta;
  }

  const UnscentedParams& params() const { return params_; }
  double lambda() const { return lambda_; }
  double gamma() const { return gamma_; }
  const Weights& mean_weights() const { return wm_; }
  const Weights& covariance_weights() const { return wc_; }

  // Sigma points of N(x, P); normalize(column) maps each point back into the state's domain
  // (angles wrapped). Returns false, leaving `out` unspecified, when P is not positive definite.
  template <class Normalize>
  bool sigma_points(const Vector<n>& x, const Covariance<n>& P, Normalize&& normalize,
                    SigmaPoints<n>& out) const {
    if (!detail::all_finite(P) || !detail::all_finite(x)) return false;
    Covariance<n> L;
    if (!detail::cholesky_lower<n>(P, L)) return false;
    from_factor(x, L, normalize, out);
    return true;
  }

  // The same from the lower Cholesky factor L of P = L L' (a filter's belief keeps the factor
  // its positive-definiteness check computed).
  template <class Normalize>
  void from_factor(const Vector<n>& x, const Covariance<n>& L, Normalize&& normalize,
                   SigmaPoints<n>& out) const {
    out.col(0) = x;
    for (int i = 0; i < n; ++i) {
      out.col(1 + i) = normalize(Vector<n>(x + gamma_ * L.col(i)));
      out.col(1 + n + i) = normalize(Vector<n>(x - gamma_ * L.col(i)));
    }
  }

  bool sigma_points(const Vector<n>& x, const Covariance<n>& P, SigmaPoints<n>& out) const {
    return sigma_points(x, P, [](const Vector<n>& v) { return v; }, out);
  }

 private:
  UnscentedParams params_;
  double lambda_ = 0.0;
  double gamma_ = 0.0;
  Weights wm_;
  Weights wc_;
};

// Weighted mean of the columns of `points` (Dim x K) with weights wm; components for which
// Model::is_angle(i) holds are averaged on the circle.
template <class Model, int Dim, int K>
Vector<Dim> weighted_mean(const Eigen::Matrix<double, Dim, K>& points,
                          const Eigen::Matrix<double, K, 1>& wm) {
  Vector<Dim> mean;
  for (int i = 0; i < Dim; ++i) {
    if (Model::is_angle(i)) {
      double s = 0.0;
      double c = 0.0;
      for (int k = 0; k < K; ++k) {
        s += wm[k] * std::sin(points(i, k));
        c += wm[k] * std::cos(points(i, k));
      }
      mean[i] = std::atan2(s, c);
    } else {
      mean[i] = points.row(i).dot(wm.transpose());
    }
  }
  return mean;
}

}  // namespace kfloc::filter

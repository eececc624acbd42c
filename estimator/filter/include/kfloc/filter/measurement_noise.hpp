#pragma once
// Measurement-noise policy: the covariance R handed to innovate()/update().
//
//   fixed(R)           R(d) = R                      full matrix, off-diagonal terms allowed
//   linear(R0, k)      sigma_i(d)   = sigma0_i + k_i d
//   quadratic(R0, k)   sigma_i(d)^2 = sigma0_i^2 + (k_i d)^2
//
// The distance-adaptive forms are the thesis' contribution: far observations are trusted less.
// sigma0_i = sqrt(R0_ii); the correlation coefficients rho_ij = R0_ij / (sigma0_i sigma0_j) of
// the base matrix are kept, so
//   R(d)_ij = rho_ij sigma_i(d) sigma_j(d) = s_i R0_ij s_j,   s_i = sigma_i(d) / sigma0_i,
// i.e. R(d) = S R0 S with S = diag(s) >= I: positive definite whenever R0 is.
// d is |distance| as given by the measurement model (filter::distance_of, e.g. the predicted
// range to a beacon); a non-finite d yields a non-finite R, which the filter rejects.
//
// The factories validate at configuration time and throw std::invalid_argument;
// covariance() never throws or allocates.
#include <cmath>
#include <stdexcept>

#include "kfloc/filter/detail/checks.hpp"
#include "kfloc/filter/traits.hpp"
#include "kfloc/filter/types.hpp"

namespace kfloc::filter {

enum class NoiseForm { Fixed, Linear, Quadratic };

template <int M>
class MeasurementNoise {
 public:
  static MeasurementNoise fixed(const Covariance<M>& R) {
    return MeasurementNoise(NoiseForm::Fixed, R, Vector<M>::Zero());
  }
  static MeasurementNoise linear(const Covariance<M>& R0, const Vector<M>& k) {
    return MeasurementNoise(NoiseForm::Linear, R0, k);
  }
  static MeasurementNoise quadratic(const Covariance<M>& R0, const Vector<M>& k) {
    return MeasurementNoise(NoiseForm::Quadratic, R0, k);
  }

  NoiseForm form() const { return form_; }
  const Covariance<M>& base() const { return R0_; }
  const Vector<M>& slope() const { return k_; }

  // R at distance d.
  Covariance<M> covariance(double d) const {
    if (form_ == NoiseForm::Fixed) return R0_;
    const double ad = std::abs(d);
    Vector<M> s;
    for (int i = 0; i < M; ++i) {
      const double kd = k_[i] * ad;
      const double sigma = form_ == NoiseForm::Linear ? sigma0_[i] + kd
                                                      : std::sqrt(sigma0_[i] * sigma0_[i] + kd * kd);
      s[i] = sigma / sigma0_[i];
    }
    // Element-wise, with each pair computed once, so that R(d) is exactly symmetric.
    Covariance<M> R;
    for (int i = 0; i < M; ++i) {
      for (int j = 0; j <= i; ++j) R(i, j) = R(j, i) = s[i] * s[j] * R0_(i, j);
    }
    return R;
  }

  // R for a measurement model at state x (uses meas.distance(x) when the model has one).
  template <class Meas>
  Covariance<M> covariance_for(const Meas& meas, const State<Meas::N>& x) const {
    static_assert(Meas::M == M, "noise dimension differs from the measurement's");
    return covariance(distance_of(meas, x));
  }

 private:
  MeasurementNoise(NoiseForm form, const Covariance<M>& R0, const Vector<M>& k)
      : form_(form), R0_(R0), k_(k) {
    if (!detail::all_finite(R0) || !R0.isApprox(R0.transpose(), 1e-12) ||
        !detail::is_positive_definite<M>(R0)) {
      throw std::invalid_argument("measurement noise: base covariance must be finite, symmetric "
                                  "and positive definite");
    }
    if (!detail::all_finite(k) || (k.array() < 0.0).any()) {
      throw std::invalid_argument("measurement noise: distance slopes k must be finite and >= 0");
    }
    R0_ = 0.5 * (R0 + R0.transpose());  // exactly symmetric from here on
    sigma0_ = R0_.diagonal().cwiseSqrt();
  }

  NoiseForm form_;
  Covariance<M> R0_;
  Vector<M> k_;
  Vector<M> sigma0_;
};

}  // namespace kfloc::filter

#pragma once
// Reads a measurement-noise policy from YAML:
//   noise:
//     covariance: [0.1, 0.1, 0.1]     # standard deviations, or a full M x M matrix
//     form: fixed | linear | quadratic   (default fixed)
//     slope: [0.001, ...]             # k_i of sigma_i(d) = sigma0_i + k_i d (linear/quadratic)

#include "kfloc/common/config.hpp"
#include "kfloc/filter/measurement_noise.hpp"

namespace kfloc::estimator {

template <int M>
filter::MeasurementNoise<M> read_noise(const Config& noise) {
  const Eigen::MatrixXd R = noise.get_covariance("covariance", M);
  const filter::Covariance<M> R0 = R;
  const std::string form = noise.get_choice("form", {"fixed", "linear", "quadratic"}, "fixed");
  if (form == "fixed") return filter::MeasurementNoise<M>::fixed(R0);
  const Eigen::VectorXd k = noise.get_vector("slope", M);
  for (int i = 0; i < M; ++i) {
    if (k[i] < 0.0) noise.fail("slope", "must hold numbers >= 0");
  }
  const filter::Vector<M> slope = k;
  return form == "linear" ? filter::MeasurementNoise<M>::linear(R0, slope)
                          : filter::MeasurementNoise<M>::quadratic(R0, slope);
}

}  // namespace kfloc::estimator

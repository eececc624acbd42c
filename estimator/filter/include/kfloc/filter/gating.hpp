#pragma once
// Chi-square innovation gate. A measurement with normalised innovation squared
//   nis = nu' S^-1 nu
// is accepted when nis <= chi2_M^-1(probability), the quantile of the chi-square distribution
// with M degrees of freedom. The quantile comes from boost::math once, at configuration time;
// a step only compares two doubles. probability = 1 disables the gate (threshold +inf).
#include <limits>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>

namespace kfloc::filter {

// Quantile of chi-square(dof) at probability p in (0, 1); +inf for p == 1. Throws
// std::invalid_argument otherwise (configuration error).
inline double chi_square_quantile(int dof, double probability) {
  if (dof < 1) throw std::invalid_argument("chi-square quantile: dof must be >= 1");
  if (!(probability > 0.0 && probability <= 1.0)) {
    throw std::invalid_argument("chi-square gate probability must be in (0, 1], got " +
                                std::to_string(probability));
  }
  if (probability == 1.0) return std::numeric_limits<double>::infinity();
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), probability);
}

template <int M>
class ChiSquareGate {
 public:
  // Gate at `probability` (e.g. 0.997): the fraction of consistent measurements it keeps.
  explicit ChiSquareGate(double probability)
      : probability_(probability), threshold_(chi_square_quantile(M, probability)) {}

  static ChiSquareGate disabled() { return ChiSquareGate(1.0); }

  double probability() const { return probability_; }
  double threshold() const { return threshold_; }
  bool accepts(double nis) const { return nis <= threshold_; }

 private:
  double probability_;
  double threshold_;
};

}  // namespace kfloc::filter

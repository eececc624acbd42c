#pragma once
// Angle helpers: wrapping to (-pi, pi] for residuals and normalised states.
#include <cmath>

namespace kfloc::filter {

inline constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to (-pi, pi]. std::remainder gives [-pi, pi]; -pi is mapped to +pi so that
// the representation is unique (a residual of exactly half a turn has one sign).
inline double wrap_angle(double a) {
  double r = std::remainder(a, 2.0 * kPi);
  return r <= -kPi ? r + 2.0 * kPi : r;
}

}  // namespace kfloc::filter

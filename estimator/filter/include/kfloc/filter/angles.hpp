#pragma once
// Angle helpers: wrapping to (-pi, pi] for residuals and normalised states.
#include <cmath>

namespace kfloc::filter {

inline constexpr double kPi = 3.14159265358979323846;

// Wraps an angle to (-pi, pi]. std::remainder gives [-pi, pi]; -pi is mapped to +pi so that
// the representation is unique (a residual of exactly half a turn has one sign).
// An angle already in (-pi, pi] is returned as it is: remainder would return it unchanged
// (the quotient a / 2pi rounds to 0, and at a = pi the tie goes to the even 0), so the
// shortcut gives the same bits without the libm call, which costs 13 ns, and most angles that
// a filter wraps (a normalised state, a small residual) are in range already.
inline double wrap_angle(double a) {
  if (a > -kPi && a <= kPi) return a;
  double r = std::remainder(a, 2.0 * kPi);
  return r <= -kPi ? r + 2.0 * kPi : r;
}

}  // namespace kfloc::filter

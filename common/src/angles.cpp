#include "kfloc/common/angles.hpp"

#include <cmath>

namespace kfloc {

double wrap_angle(double angle) {
  const double two_pi = 2.0 * M_PI;
  double a = std::fmod(angle + M_PI, two_pi);
  if (a < 0.0) a += two_pi;
  a -= M_PI;  // now in [-pi, pi)
  return a == -M_PI ? M_PI : a;
}

}  // namespace kfloc

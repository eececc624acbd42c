#pragma once
// Resolution of a sensor output: x -> step * round(x / step); step 0 leaves x unchanged.
// The quantisation error is uniform in [-step/2, step/2] (variance step^2 / 12) when the
// signal moves over many steps.

#include <cmath>

namespace kfloc::sensors {

inline double quantize(double x, double step) {
  return step > 0.0 ? step * std::round(x / step) : x;
}

}  // namespace kfloc::sensors

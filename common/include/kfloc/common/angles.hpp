#pragma once
// Angle wrapping for the simulation and the drivers. (The filter core, which depends on Eigen
// alone, has its own in kfloc/filter/angles.hpp.)

namespace kfloc {

// Wraps an angle to (-pi, pi].
double wrap_angle(double angle);

}  // namespace kfloc

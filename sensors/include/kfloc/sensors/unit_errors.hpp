#pragma once
// The errors that set one unit of an instrument apart from another of the same model: its
// constant bias and its scale factor. A data sheet's "+-0.2 cm/s, +-0.3 %" is the spread
// over a fleet, not the value of every unit, so a Monte Carlo over seeds must give each run
// its own unit: drawn once at the start of the run,
//   bias_i ~ N(bias.constant_i, bias.constant_sigma_i^2),  s ~ N(scale_factor, scale_factor_sigma^2),
// from the sensor's own stream "<sensor>/unit" (the same seed gives the same unit, another
// seed another one, and no other element's draws move). A sigma of 0 keeps the configured
// value exactly, so configurations without draws are unchanged to the bit.

#include <Eigen/Dense>
#include <cstdint>

#include "kfloc/scenario/sensor_params.hpp"

namespace kfloc::sensors {

struct UnitErrors {
  Eigen::VectorXd bias;       // constant bias per channel
  double scale_factor = 0.0;  // measured = (1 + scale_factor) clean + ...
};

UnitErrors draw_unit_errors(const scenario::SensorParams& params, std::uint64_t scenario_seed);

// True when the sensor's unit is drawn (any constant_sigma or scale_factor_sigma > 0).
bool draws_unit_errors(const scenario::SensorParams& params);

}  // namespace kfloc::sensors

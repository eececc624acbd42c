#pragma once
// The Gauss-Markov sensor-error terms the benchmarks' 11-state underwater model runs with:
// sigma 0.02, tau 0.5 s for every term (config/underwater.yaml's values, except its depth
// sigma of 0.05 m; a step's time does not depend on them).
#include "kfloc/models/underwater_process.hpp"

namespace kfloc::bench {

inline models::SensorErrors sensor_errors() {
  models::SensorErrors e;
  for (auto& term : e.terms) term = {0.02, 0.5};
  return e;
}

}  // namespace kfloc::bench

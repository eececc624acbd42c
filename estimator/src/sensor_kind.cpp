#include "kfloc/estimator/measurement.hpp"

namespace kfloc::estimator {

const char* to_string(SensorKind kind) {
  switch (kind) {
    case SensorKind::Attitude: return "attitude";
    case SensorKind::Velocity: return "velocity";
    case SensorKind::Depth: return "depth";
    case SensorKind::Range: return "range";
    case SensorKind::Odometry: return "odometry";
    case SensorKind::Landmark: return "landmark";
  }
  return "unknown";
}

}  // namespace kfloc::estimator

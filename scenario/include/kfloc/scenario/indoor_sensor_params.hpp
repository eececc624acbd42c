#pragma once
// The configuration keys of the indoor sensors (odometry, lrf): read on top of a base
// and written back complete. Called by read_sensor_params() / to_yaml() for those kinds.

#include <yaml-cpp/yaml.h>

#include "kfloc/common/config.hpp"
#include "kfloc/scenario/sensor_params.hpp"

namespace kfloc::scenario {

// Reads the odometry or lrf keys present in `c` into p.odometry / p.lrf.
void read_indoor_keys(const Config& c, SensorParams& p);
// Adds the odometry or lrf keys of p to `out` (angles in degrees, as read).
void indoor_keys_to_yaml(const SensorParams& p, YAML::Node& out);

}  // namespace kfloc::scenario

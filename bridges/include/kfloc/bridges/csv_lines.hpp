#pragma once
// kfloc's CSV line format for sensors that have no standard protocol (docs/vehicle.md):
//   depth,<metres>                 positive down        -> depth_t
//   range,<beacon id>,<metres>     slant range, id >= 1 -> range_t on SENSOR_RANGE<id>
// Blank lines and lines starting with '#' are ignored.

#include <string_view>

#include "kfloc/bridges/reading.hpp"

namespace kfloc::bridges {

ParsedLine parse_csv(std::string_view line);

}  // namespace kfloc::bridges

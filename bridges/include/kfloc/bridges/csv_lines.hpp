#pragma once
// kfloc's CSV line format for sensors that have no standard protocol (docs/vehicle.md):
//   depth,<metres>                 positive down        -> depth_t
//   range,<beacon id>,<metres>     slant range, id >= 1 -> range_t on SENSOR_RANGE<id>
//   usbl,<n>,<e>,<d>,<ship n>,<ship e>,<ship d>
//                                  a USBL fix and the transceiver it was measured from,
//                                  world NED metres (as the ship's telemetry sends them)
//                                                       -> usbl_t on SENSOR_USBL
// Blank lines and lines starting with '#' are ignored.

#include <string_view>

#include "kfloc/bridges/reading.hpp"

namespace kfloc::bridges {

ParsedLine parse_csv(std::string_view line);

}  // namespace kfloc::bridges

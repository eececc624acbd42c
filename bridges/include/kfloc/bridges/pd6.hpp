#pragma once
// Teledyne RDI PD6 output (the DVL's ASCII format), bottom-track velocity sentences:
//   :BS,±TTTTT,±LLLLL,±NNNNN,S          ship-referenced: transverse (+ to starboard),
//                                        longitudinal (+ forward), normal (+ up), mm/s
//   :BI,±XXXXX,±YYYYY,±ZZZZZ,±EEEEE,S   instrument-referenced: X, Y, Z, error velocity,
//                                        mm/s; the instrument mounted with Y forward and
//                                        X to starboard (beam 3 forward), Z up
// S is A (good) or V (bad): bottom lock. -32768 marks a velocity the DVL could not measure
// (no bottom lock either). kfloc's body frame is x forward, y starboard, z down, so
//   u = longitudinal (Y), v = transverse (X), w = -normal (-Z).
// Other PD6 sentences (:SA, :TS, :WI, :BE, :BD, ...) are ignored.

#include <string_view>

#include "kfloc/bridges/reading.hpp"

namespace kfloc::bridges {

ParsedLine parse_pd6(std::string_view line);

}  // namespace kfloc::bridges

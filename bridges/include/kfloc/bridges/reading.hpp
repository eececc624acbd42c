#pragma once
// What a line of a sensor's own protocol becomes: one kfloc sensor message without its time
// stamp and sequence number (the bridge adds both), or why the line was not used.

#include <string>
#include <variant>

#include "kfloc/ahrs_t.hpp"
#include "kfloc/depth_t.hpp"
#include "kfloc/dvl_t.hpp"
#include "kfloc/range_t.hpp"
#include "kfloc/usbl_t.hpp"

namespace kfloc::bridges {

using Reading = std::variant<dvl_t, ahrs_t, depth_t, range_t, usbl_t>;

enum class LineStatus {
  Parsed,       // `reading` holds the message
  Ignored,      // a well-formed line this bridge does not use (another sentence type)
  Malformed,    // not a line of the protocol, or a field that does not parse
  BadChecksum,  // NMEA: the checksum does not match
};

struct ParsedLine {
  LineStatus status = LineStatus::Malformed;
  Reading reading;
  std::string why;  // for Malformed / BadChecksum: what was wrong (for debug logs)

  static ParsedLine ok(Reading r) { return {LineStatus::Parsed, std::move(r), {}}; }
  static ParsedLine ignored() { return {LineStatus::Ignored, {}, {}}; }
  static ParsedLine malformed(std::string why) { return {LineStatus::Malformed, {}, std::move(why)}; }
};

}  // namespace kfloc::bridges

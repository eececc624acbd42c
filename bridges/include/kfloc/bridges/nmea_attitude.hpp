#pragma once
// NMEA 0183 attitude and heading -> ahrs_t. Every sentence must carry a valid checksum
// (*hh, the XOR of the characters between '$' and '*').
//   $--HDT,hhh.h,T*hh       true heading, degrees: remembered for the next attitude
//   $PASHR,hhmmss.sss,hhh.hh,T,rrr.rr,ppp.pp,...*hh   heading (true), roll, pitch, degrees
//                           (roll + port side up, pitch + bow up): one ahrs_t
// kfloc's attitude is ZYX Euler in radians, roll + starboard down (= port up), pitch + bow
// up, yaw = heading wrapped to (-pi, pi]. A PASHR without its heading field takes the last
// HDT's. Neither sentence carries body rates: they are published as 0 (kfloc's models use
// the attitude only). An HDT heading older than kMaxHeadingAge is not used: a PASHR without
// heading is then malformed (a dead heading source must not freeze the yaw). Other
// sentences are ignored.

#include <optional>
#include <string_view>

#include "kfloc/bridges/reading.hpp"
#include "kfloc/common/clock.hpp"

namespace kfloc::bridges {

// Whether the sentence's checksum is present and right.
bool nmea_checksum_ok(std::string_view sentence);

class NmeaAttitude {
 public:
  static constexpr Utime kMaxHeadingAge = 2000000;  // us

  // `receive_utime`: when the line arrived (for the age of a remembered heading).
  ParsedLine parse(std::string_view line, Utime receive_utime = 0);

 private:
  std::optional<double> heading_deg_;  // of the last HDT
  Utime heading_utime_ = 0;
};

}  // namespace kfloc::bridges

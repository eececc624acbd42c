#pragma once
// NMEA 0183 attitude and heading -> ahrs_t. Every sentence must carry a valid checksum
// (*hh, the XOR of the characters between '$' and '*').
//   $--HDT,hhh.h,T*hh       true heading, degrees: remembered for the next attitude
//   $PASHR,hhmmss.sss,hhh.hh,T,rrr.rr,ppp.pp,...*hh   heading (true), roll, pitch, degrees
//                           (roll + port side up, pitch + bow up): one ahrs_t
// kfloc's attitude is ZYX Euler in radians, roll + starboard down (= port up), pitch + bow
// up, yaw = heading wrapped to (-pi, pi]. A PASHR without its heading field takes the last
// HDT's. Neither sentence carries body rates: they are published as 0 (kfloc's models use
// the attitude only). Other sentences are ignored.

#include <optional>
#include <string_view>

#include "kfloc/bridges/reading.hpp"

namespace kfloc::bridges {

// Whether the sentence's checksum is present and right.
bool nmea_checksum_ok(std::string_view sentence);

class NmeaAttitude {
 public:
  ParsedLine parse(std::string_view line);

 private:
  std::optional<double> heading_deg_;  // of the last HDT
};

}  // namespace kfloc::bridges

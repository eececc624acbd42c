#include "kfloc/bridges/nmea_attitude.hpp"

#include <cmath>

#include "kfloc/bridges/fields.hpp"
#include "kfloc/common/angles.hpp"

namespace kfloc::bridges {
namespace {
constexpr double kDeg = M_PI / 180.0;

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// "$PASHR,..." -> "PASHR,...": the part the checksum covers.
std::string_view body(std::string_view sentence) {
  const std::size_t star = sentence.rfind('*');
  return sentence.substr(1, star - 1);
}
}  // namespace

bool nmea_checksum_ok(std::string_view s) {
  const std::size_t star = s.rfind('*');
  if (s.empty() || s.front() != '$' || star == std::string_view::npos || star + 3 != s.size()) {
    return false;
  }
  const int hi = hex_digit(s[star + 1]), lo = hex_digit(s[star + 2]);
  if (hi < 0 || lo < 0) return false;
  unsigned char sum = 0;
  for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(s[i]);
  return sum == static_cast<unsigned char>(hi * 16 + lo);
}

ParsedLine NmeaAttitude::parse(std::string_view line, Utime receive_utime) {
  if (line.empty() || line.front() != '$') return ParsedLine::malformed("not an NMEA sentence");
  if (!nmea_checksum_ok(line)) return {LineStatus::BadChecksum, {}, "checksum missing or wrong"};
  const auto f = split_fields(body(line));
  // The talker id (GP, HE, IN, ...) is any two letters before HDT.
  if (f[0].size() == 5 && f[0].substr(2) == "HDT") {
    if (f.size() < 3 || f[2] != "T") return ParsedLine::malformed("HDT without T");
    const auto heading = parse_number(f[1]);
    if (!heading) return ParsedLine::malformed("HDT heading is not a number");
    heading_deg_ = *heading;
    heading_utime_ = receive_utime;
    return ParsedLine::ignored();  // the attitude comes with the next PASHR
  }
  if (f[0] != "PASHR") return ParsedLine::ignored();
  if (f.size() < 6) return ParsedLine::malformed("PASHR with too few fields");
  double heading_deg = 0.0;
  if (f[2].empty()) {  // the last HDT's, while it is fresh
    if (!heading_deg_ || saturating_sub(receive_utime, heading_utime_) > kMaxHeadingAge) {
      return ParsedLine::malformed("PASHR without heading and no recent HDT");
    }
    heading_deg = *heading_deg_;
  } else {
    if (f[3] != "T") return ParsedLine::malformed("PASHR heading is not true");
    const auto h = parse_number(f[2]);
    if (!h) return ParsedLine::malformed("PASHR heading is not a number");
    heading_deg = *h;
  }
  const auto roll = parse_number(f[4]), pitch = parse_number(f[5]);
  if (!roll || !pitch) return ParsedLine::malformed("PASHR angle is not a number");
  ahrs_t m{};
  m.attitude[0] = wrap_angle(*roll * kDeg);
  m.attitude[1] = *pitch * kDeg;
  m.attitude[2] = wrap_angle(heading_deg * kDeg);
  return ParsedLine::ok(m);
}

}  // namespace kfloc::bridges

// The protocol parsers: PD6 bottom track into the body frame, NMEA attitude with checksums,
// kfloc's CSV lines; every bad field is refused, not guessed.
#include <gtest/gtest.h>

#include <cmath>

#include "kfloc/bridges/csv_lines.hpp"
#include "kfloc/bridges/nmea_attitude.hpp"
#include "kfloc/bridges/pd6.hpp"

using namespace kfloc;
using namespace kfloc::bridges;

namespace {
dvl_t dvl(const ParsedLine& p) {
  EXPECT_EQ(p.status, LineStatus::Parsed) << p.why;
  return std::get<dvl_t>(p.reading);
}

// "$BODY*hh" with the right checksum.
std::string nmea(const std::string& body) {
  unsigned char sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", sum);
  return "$" + body + "*" + hex;
}
}  // namespace

TEST(Pd6, ShipReferencedBottomTrackIsTheBodyVelocity) {
  const dvl_t m = dvl(parse_pd6(":BS,+00120,+01000,-00050,A"));
  EXPECT_DOUBLE_EQ(m.velocity[0], 1.000);  // longitudinal: forward
  EXPECT_DOUBLE_EQ(m.velocity[1], 0.120);  // transverse: starboard
  EXPECT_DOUBLE_EQ(m.velocity[2], 0.050);  // normal -50 (down): w = +0.05
  EXPECT_TRUE(m.bottom_lock);
}

TEST(Pd6, InstrumentReferencedStatusVAndTheMissingMarkerMeanNoLock) {
  const dvl_t bi = dvl(parse_pd6(":BI,-00200,+00800,+00010,+00003,A"));
  EXPECT_DOUBLE_EQ(bi.velocity[0], 0.8);   // Y forward
  EXPECT_DOUBLE_EQ(bi.velocity[1], -0.2);  // X starboard
  EXPECT_DOUBLE_EQ(bi.velocity[2], -0.01); // Z up
  EXPECT_TRUE(bi.bottom_lock);
  EXPECT_FALSE(dvl(parse_pd6(":BS,+00120,+01000,-00050,V")).bottom_lock);
  EXPECT_FALSE(dvl(parse_pd6(":BS,-32768,-32768,-32768,A")).bottom_lock);
}

TEST(Pd6, FieldsPaddedWithSpacesAreRead) {
  const dvl_t m = dvl(parse_pd6(":BS, +00120, +01000, -00050,A"));
  EXPECT_DOUBLE_EQ(m.velocity[0], 1.0);
  EXPECT_TRUE(m.bottom_lock);
}

TEST(Pd6, OtherSentencesAreIgnoredAndBadOnesRefused) {
  EXPECT_EQ(parse_pd6(":SA,+00.50,-01.20,045.00").status, LineStatus::Ignored);
  EXPECT_EQ(parse_pd6(":TS,15121008301200,35.0,+15.0,0000.0,1500.0,0").status, LineStatus::Ignored);
  for (const char* bad : {"BS,+00120,+01000,-00050,A", ":BS,+00120,+01000,A",
                          ":BS,+0012x,+01000,-00050,A", ":BS,+00120,+01000,-00050,X",
                          ":BS,+00120,+01000,-00050,A,extra", ":BS,++0120,+01000,-00050,A", ""}) {
    EXPECT_EQ(parse_pd6(bad).status, LineStatus::Malformed) << bad;
  }
}

TEST(NmeaAttitude, ChecksumsAreCheckedAndAnglesConverted) {
  // XOR of "HEHDT,123.4,T" is 0x2B, computed by hand; lower-case hex is accepted too.
  EXPECT_TRUE(nmea_checksum_ok("$HEHDT,123.4,T*2B"));
  EXPECT_TRUE(nmea_checksum_ok("$HEHDT,123.4,T*2b"));
  EXPECT_FALSE(nmea_checksum_ok("$HEHDT,123.4,T*2A"));
  EXPECT_FALSE(nmea_checksum_ok("$HEHDT,123.4,T*2"));
  EXPECT_EQ(nmea("HEHDT,123.4,T"), "$HEHDT,123.4,T*2B");
  NmeaAttitude parser;
  const std::string pashr = nmea("PASHR,120000.000,350.00,T,2.50,-1.25,0.10,0.01,0.01,0.02,1");
  const ParsedLine p = parser.parse(pashr);
  ASSERT_EQ(p.status, LineStatus::Parsed) << p.why;
  const auto& a = std::get<ahrs_t>(p.reading);
  EXPECT_NEAR(a.attitude[0], 2.5 * M_PI / 180, 1e-12);
  EXPECT_NEAR(a.attitude[1], -1.25 * M_PI / 180, 1e-12);
  EXPECT_NEAR(a.attitude[2], -10.0 * M_PI / 180, 1e-12);  // 350 deg wrapped
  EXPECT_EQ(a.angular_rate[0], 0.0);
  std::string bad = pashr;
  bad[bad.size() - 1] = bad[bad.size() - 1] == '0' ? '1' : '0';
  EXPECT_EQ(parser.parse(bad).status, LineStatus::BadChecksum);
  EXPECT_EQ(parser.parse(pashr.substr(0, pashr.rfind('*'))).status, LineStatus::BadChecksum);
  EXPECT_EQ(parser.parse("$PASHR,garbage").status, LineStatus::BadChecksum);
  EXPECT_EQ(parser.parse("PASHR,1,2").status, LineStatus::Malformed);
  EXPECT_EQ(parser.parse(nmea("GPGGA,1,2,3")).status, LineStatus::Ignored);
  EXPECT_EQ(parser.parse(nmea("PASHR,1,abc,T,1,2")).status, LineStatus::Malformed);
}

TEST(NmeaAttitude, APashrWithoutHeadingTakesTheLastHdt) {
  NmeaAttitude parser;
  EXPECT_EQ(parser.parse(nmea("PASHR,1,,,1.0,2.0")).status, LineStatus::Malformed);  // no HDT yet
  EXPECT_EQ(parser.parse(nmea("HEHDT,90.0,T")).status, LineStatus::Ignored);
  const ParsedLine p = parser.parse(nmea("PASHR,1,,,1.0,2.0"), 1'000'000);
  ASSERT_EQ(p.status, LineStatus::Parsed) << p.why;
  EXPECT_NEAR(std::get<ahrs_t>(p.reading).attitude[2], M_PI / 2, 1e-12);
  // The heading source went silent: after 2 s its heading is not used any more.
  EXPECT_EQ(parser.parse(nmea("PASHR,1,,,1.0,2.0"), NmeaAttitude::kMaxHeadingAge + 1).status,
            LineStatus::Malformed);
}

TEST(CsvLines, AUsblFixCarriesItsTransceiver) {
  const ParsedLine u = parse_csv("usbl,20.5,35.25,12,50,-40,3");
  ASSERT_EQ(u.status, LineStatus::Parsed);
  const auto& m = std::get<usbl_t>(u.reading);
  EXPECT_DOUBLE_EQ(m.position[1], 35.25);
  EXPECT_DOUBLE_EQ(m.position[2], 12.0);
  EXPECT_DOUBLE_EQ(m.transceiver[0], 50.0);
  EXPECT_DOUBLE_EQ(m.transceiver[1], -40.0);
  for (const char* bad : {"usbl,1,2,3,4,5", "usbl,1,2,3,4,5,6,7", "usbl,1,2,x,4,5,6", "usbl,1,2,3,4,nan,6"}) {
    EXPECT_EQ(parse_csv(bad).status, LineStatus::Malformed) << bad;
  }
}

TEST(CsvLines, DepthAndRangesAndNothingElse) {
  const ParsedLine d = parse_csv("depth,12.25");
  ASSERT_EQ(d.status, LineStatus::Parsed);
  EXPECT_DOUBLE_EQ(std::get<depth_t>(d.reading).depth, 12.25);
  const ParsedLine r = parse_csv("range,3,104.5");
  ASSERT_EQ(r.status, LineStatus::Parsed);
  EXPECT_EQ(std::get<range_t>(r.reading).beacon_id, 3);
  EXPECT_DOUBLE_EQ(std::get<range_t>(r.reading).range, 104.5);
  EXPECT_EQ(parse_csv("# a comment").status, LineStatus::Ignored);
  for (const char* bad : {"depth", "depth,abc", "depth,1,2", "range,0,5", "range,x,5",
                          "range,2", "range,2,nan", "speed,1"}) {
    EXPECT_EQ(parse_csv(bad).status, LineStatus::Malformed) << bad;
  }
}

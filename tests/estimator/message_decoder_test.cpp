// Decoding, one function per sensor kind: every kind's fields land where the fusers read
// them, and bytes that are not the sensor's message are told apart from a sensor's own
// "no valid value" (DVL without bottom lock) and from another beacon's range.
#include <gtest/gtest.h>

#include "kfloc/estimator/message_decoder.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/lrf_scan_t.hpp"
#include "kfloc/usbl_t.hpp"
#include "kfloc/wheel_odometry_t.hpp"
#include "node_messages.hpp"

using namespace kfloc;
using namespace kfloc::estimator;
using kfloc::estimator::testing::encode;
using kfloc::estimator::testing::Message;

namespace {
SensorSpec spec(SensorKind kind, int id = 0) {
  SensorSpec s;
  s.name = "sensor";
  s.channel = "SENSOR_X";
  s.kind = kind;
  s.id = id;
  s.limits = default_limits(kind);
  return s;
}

DecodedMessage decode(const SensorSpec& s, const Message& msg, int sensor = 3) {
  DecodedMessage out;
  decode_message(s, sensor, msg.bytes.data(), static_cast<int>(msg.bytes.size()), 777, out);
  return out;
}
}  // namespace

TEST(MessageDecoder, AhrsDvlDepthAndRangeFillTheirComponentsAndHeader) {
  ahrs_t a{};
  a.utime = 1000;
  a.seq = 7;
  for (int k = 0; k < 3; ++k) {
    a.attitude[k] = 0.1 * (k + 1);
    a.angular_rate[k] = -0.01 * (k + 1);
  }
  const auto ahrs = decode(spec(SensorKind::Attitude), encode("SENSOR_AHRS", a));
  ASSERT_EQ(ahrs.outcome, Decoded::Ok);
  ASSERT_EQ(ahrs.parts.size(), 1u);
  const Measurement& m = ahrs.parts[0];
  EXPECT_EQ(m.utime, 1000);
  EXPECT_EQ(m.seq, 7);
  EXPECT_EQ(m.sensor, 3);
  EXPECT_EQ(m.arrival, 777);
  EXPECT_EQ(m.kind, SensorKind::Attitude);
  EXPECT_EQ(m.dim, 6);
  EXPECT_DOUBLE_EQ(m.z[2], 0.3);
  EXPECT_DOUBLE_EQ(m.z[5], -0.03);

  dvl_t v{};
  v.utime = 2000;
  v.bottom_lock = true;
  v.velocity[1] = 0.5;
  const auto dvl = decode(spec(SensorKind::Velocity), encode("SENSOR_DVL", v));
  ASSERT_EQ(dvl.outcome, Decoded::Ok);
  EXPECT_EQ(dvl.parts[0].dim, 3);
  EXPECT_DOUBLE_EQ(dvl.parts[0].z[1], 0.5);

  depth_t d{};
  d.depth = 12.5;
  const auto depth = decode(spec(SensorKind::Depth), encode("SENSOR_DEPTH", d));
  ASSERT_EQ(depth.outcome, Decoded::Ok);
  EXPECT_DOUBLE_EQ(depth.parts[0].z[0], 12.5);

  range_t r{};
  r.beacon_id = 2;
  r.range = 40.0;
  const auto range = decode(spec(SensorKind::Range, 2), encode("SENSOR_RANGE2", r));
  ASSERT_EQ(range.outcome, Decoded::Ok);
  EXPECT_EQ(range.parts[0].id, 2);
  EXPECT_DOUBLE_EQ(range.parts[0].z[0], 40.0);
}

TEST(MessageDecoder, UsblCarriesTheFixAndItsTransceiverAndAShortMessageIsMalformed) {
  usbl_t u{};
  u.utime = 3000;
  u.seq = 9;
  for (int k = 0; k < 3; ++k) {
    u.position[k] = 10.0 * (k + 1);
    u.transceiver[k] = -1.0 * (k + 1);
  }
  const auto fix = decode(spec(SensorKind::Usbl), encode("SENSOR_USBL", u));
  ASSERT_EQ(fix.outcome, Decoded::Ok);
  ASSERT_EQ(fix.parts.size(), 1u);
  const Measurement& m = fix.parts[0];
  EXPECT_EQ(m.kind, SensorKind::Usbl);
  EXPECT_EQ(m.dim, 6);
  EXPECT_EQ(m.seq, 9);
  EXPECT_DOUBLE_EQ(m.z[UsblZ::n], 10.0);
  EXPECT_DOUBLE_EQ(m.z[UsblZ::d], 30.0);
  EXPECT_DOUBLE_EQ(m.z[UsblZ::transceiver_e], -2.0);
  Message truncated = encode("SENSOR_USBL", u);
  truncated.bytes.resize(truncated.bytes.size() - 8);
  EXPECT_EQ(decode(spec(SensorKind::Usbl), truncated).outcome, Decoded::Malformed);
}

TEST(MessageDecoder, AnotherBeaconsRangeIsNotThisSensorsAndNoBottomLockIsNoFix) {
  range_t r{};
  r.beacon_id = 4;
  EXPECT_EQ(decode(spec(SensorKind::Range, 2), encode("SENSOR_RANGE", r)).outcome,
            Decoded::OtherSensor);
  dvl_t v{};
  v.bottom_lock = false;
  const auto dvl = decode(spec(SensorKind::Velocity), encode("SENSOR_DVL", v));
  EXPECT_EQ(dvl.outcome, Decoded::NoFix);
  EXPECT_TRUE(dvl.parts.empty());
}

TEST(MessageDecoder, BytesOfAnotherTypeTruncatedOrTrailingAreMalformed) {
  depth_t d{};
  d.depth = 3.0;
  const Message depth = encode("SENSOR_DEPTH", d);
  EXPECT_EQ(decode(spec(SensorKind::Range, 1), depth).outcome, Decoded::Malformed);
  Message truncated = depth;
  truncated.bytes.pop_back();
  EXPECT_EQ(decode(spec(SensorKind::Depth), truncated).outcome, Decoded::Malformed);
  Message trailing = depth;
  trailing.bytes.push_back(0);
  EXPECT_EQ(decode(spec(SensorKind::Depth), trailing).outcome, Decoded::Malformed);
  EXPECT_EQ(decode(spec(SensorKind::Depth), Message{"SENSOR_DEPTH", {}}).outcome,
            Decoded::Malformed);
}

TEST(MessageDecoder, OdometryCarriesWheelTravelAndAnIntervalOutsideTenSecondsIsImplausible) {
  wheel_odometry_t o{};
  o.dt = 0.02;
  o.velocity = 1.0;
  o.yaw_rate = 0.1;
  o.delta_left = 0.019;
  o.delta_right = 0.021;
  auto odo = decode(spec(SensorKind::Odometry), encode("SENSOR_ODOMETRY", o));
  ASSERT_EQ(odo.outcome, Decoded::Ok);
  EXPECT_TRUE(odo.plausible);
  EXPECT_DOUBLE_EQ(odo.parts[0].z[0], 1.0);
  EXPECT_DOUBLE_EQ(odo.parts[0].z[1], 0.1);
  EXPECT_DOUBLE_EQ(odo.parts[0].z[2], 0.019);
  EXPECT_DOUBLE_EQ(odo.parts[0].z[3], 0.021);
  EXPECT_DOUBLE_EQ(odo.parts[0].aux, 0.02);
  for (double dt : {-0.001, kMaxOdometryInterval + 0.001}) {
    o.dt = dt;
    odo = decode(spec(SensorKind::Odometry), encode("SENSOR_ODOMETRY", o));
    EXPECT_EQ(odo.outcome, Decoded::Ok);
    EXPECT_FALSE(odo.plausible) << dt;
  }
}

TEST(MessageDecoder, AScanGivesOneMeasurementPerObservationAndTheBufferIsReused) {
  lrf_scan_t scan{};
  scan.utime = 5000;
  scan.seq = 9;
  for (int k = 0; k < 3; ++k) {
    landmark_observation_t obs{};
    obs.landmark_id = k == 1 ? -1 : 10 + k;
    obs.range = 1.0 + k;
    obs.bearing = 0.1 * k;
    scan.observations.push_back(obs);
  }
  scan.num_observations = 3;
  DecodedMessage out;
  const Message bytes = encode("SENSOR_LRF", scan);
  decode_message(spec(SensorKind::Landmark), 5, bytes.bytes.data(),
                 static_cast<int>(bytes.bytes.size()), 1, out);
  ASSERT_EQ(out.outcome, Decoded::Ok);
  ASSERT_EQ(out.parts.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const Measurement& m = out.parts[static_cast<std::size_t>(k)];
    EXPECT_EQ(m.part, k);
    EXPECT_EQ(m.utime, 5000);
    EXPECT_EQ(m.seq, 9);
    EXPECT_EQ(m.id, k == 1 ? -1 : 10 + k);
    EXPECT_DOUBLE_EQ(m.z[0], 1.0 + k);
    EXPECT_DOUBLE_EQ(m.z[1], 0.1 * k);
  }
  // The next message into the same buffer holds only its own measurement.
  depth_t d{};
  const Message depth = encode("SENSOR_DEPTH", d);
  decode_message(spec(SensorKind::Depth), 1, depth.bytes.data(),
                 static_cast<int>(depth.bytes.size()), 2, out);
  EXPECT_EQ(out.parts.size(), 1u);
  // A malformed one holds none.
  decode_message(spec(SensorKind::Landmark), 5, depth.bytes.data(),
                 static_cast<int>(depth.bytes.size()), 3, out);
  EXPECT_EQ(out.outcome, Decoded::Malformed);
  EXPECT_TRUE(out.parts.empty());
}

// The table of kinds: each row is its own kind's (generated index = the row's kind), found
// by its name, with a z that fits Measurement, and the models' kinds as their builders list
// them.
TEST(SensorKinds, EachRowIsItsKindsAndFitsAMeasurement) {
  for (std::size_t i = 0; i < kSensorKindCount; ++i) {
    const auto kind = static_cast<SensorKind>(i);
    const SensorKindInfo& row = kind_info(kind);
    EXPECT_EQ(row.kind, kind) << row.name;
    EXPECT_EQ(kind_named(row.name), kind);
    EXPECT_STREQ(to_string(kind), row.name);
    EXPECT_GE(row.dimension, 1);
    EXPECT_LE(row.dimension, Measurement::kMaxDim);
    EXPECT_NE(row.decode, nullptr);
    for (std::size_t k = 0; k < static_cast<std::size_t>(row.dimension); ++k) {
      EXPECT_LT(row.limits.min[k], row.limits.max[k]);
    }
  }
  EXPECT_EQ(kind_names("underwater"),
            (std::vector<std::string>{"attitude", "velocity", "depth", "range", "usbl"}));
  EXPECT_EQ(kind_names("indoor"), (std::vector<std::string>{"odometry", "landmark"}));
  EXPECT_THROW(kind_named("sonar"), std::invalid_argument);
}

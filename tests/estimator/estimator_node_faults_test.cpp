// Bad input at the estimator node: messages far in the future or past, duplicates, values
// no sensor reports, a clock that jumps, sensors that go quiet. Each is counted under its
// own reason and leaves the estimates exactly as the run without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "kfloc/estimator_status_t.hpp"
#include "node_messages.hpp"

namespace kfloc::estimator {
namespace {

using testing::as_messages;
using testing::encode;
using testing::Message;
using testing::RecordingPublisher;

// The node on `scenario` (kScenario by default), fed `input` with arrival time 0.
struct NodeRun {
  explicit NodeRun(const std::vector<Message>& input, const std::string& algorithm = "ekf",
               const std::string& scenario = testing::kScenario) {
    const auto config = Config::parse(scenario, "test-scenario");
    node = std::make_unique<EstimatorNode>(
        make_estimator(config, algorithm),
        read_node_options(config.child("estimator"), algorithm), pub);
    for (const auto& m : input) feed(m);
  }
  void feed(const Message& m) {
    node->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 0);
  }
  // Estimates and innovations (the status carries the counters and INPUTS the record of
  // the inputs, which are meant to differ).
  std::vector<Message> outputs() const {
    std::vector<Message> out;
    for (const auto& m : pub.messages) {
      if (m.channel.rfind("STATUS_", 0) != 0 && m.channel.rfind("INPUTS_", 0) != 0) {
        out.push_back(m);
      }
    }
    return out;
  }
  RecordingPublisher pub;
  std::unique_ptr<EstimatorNode> node;
};

Message range_at(int beacon, Utime utime, double range, std::int64_t seq = 123456) {
  range_t r{};
  r.utime = utime;
  r.seq = seq;
  r.beacon_id = beacon;
  r.range = range;
  return encode("SENSOR_RANGE" + std::to_string(beacon), r);
}

// Every sensor message starts with its utime: a big-endian int64 after LCM's 8-byte
// fingerprint.
Utime utime_of(const Message& m) {
  std::uint64_t t = 0;
  for (std::size_t i = 8; i < 16; ++i) t = (t << 8) | m.bytes[i];
  return static_cast<Utime>(t);
}

TEST(EstimatorNodeFaults, OneMessageFarAheadIsRejectedAsFutureAndChangesNothing) {
  const auto input = as_messages(testing::make_dataset(30.0, 21));
  const NodeRun clean(input);
  for (const Utime ahead : {Utime{1000000000000}, Utime{20000000}, Utime{600000}}) {
    std::vector<Message> bad = input;
    const std::size_t at = bad.size() / 2;
    bad.insert(bad.begin() + static_cast<std::ptrdiff_t>(at),
               range_at(1, utime_of(bad[at - 1]) + ahead, 50.0));
    const NodeRun run(bad);
    EXPECT_EQ(run.node->counters().future, 1) << ahead;
    EXPECT_EQ(run.node->status().sensors[testing::kRange1].rejected_future, 1);
    EXPECT_TRUE(run.outputs() == clean.outputs()) << "ahead " << ahead << " us";
  }
}

// Times outside [0, 2^62] (near the int64 limits) are invalid; nothing overflows.
TEST(EstimatorNodeFaults, TimesNearTheInt64LimitsAreInvalid) {
  const auto input = as_messages(testing::make_dataset(20.0, 22));
  const NodeRun clean(input);
  std::vector<Message> bad = input;
  bad.insert(bad.begin() + 3, range_at(2, std::numeric_limits<Utime>::max(), 50.0));
  bad.insert(bad.begin() + 700, range_at(2, std::numeric_limits<Utime>::min(), 50.0));
  bad.insert(bad.begin() + 900, range_at(2, -1, 50.0));
  bad.insert(bad.begin() + 1100, range_at(2, kMaxUtime + 1, 50.0));
  const NodeRun run(bad);
  EXPECT_EQ(run.node->counters().invalid, 4);
  EXPECT_TRUE(run.outputs() == clean.outputs());
}

// Before any input the status is defined: every sensor stale, the filter initialising.
TEST(EstimatorNodeFaults, StatusBeforeAnyInputIsDefined) {
  const NodeRun run({});
  const auto s = run.node->status();
  EXPECT_EQ(+s.health, +estimator_status_t::HEALTH_INITIALIZING);
  ASSERT_EQ(s.num_sensors, 7);
  for (const auto& a : s.sensors) EXPECT_TRUE(a.stale) << a.sensor;
  EXPECT_EQ(s.utime, 0);
}

// The same message six times, and a burst of 100,000 copies, is fused once.
TEST(EstimatorNodeFaults, CopiesOfAMessageAreFusedOnce) {
  const auto input = as_messages(testing::make_dataset(30.0, 23));
  const NodeRun clean(input);
  std::vector<Message> copies;
  std::int64_t expected = 0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    copies.push_back(input[i]);
    if (input[i].channel.rfind("SENSOR_RANGE", 0) == 0 && i % 7 == 0) {
      for (int k = 0; k < 5; ++k) copies.push_back(input[i]);
      expected += 5;
    }
  }
  const NodeRun run(copies);
  EXPECT_GT(expected, 500);
  EXPECT_EQ(run.node->counters().duplicate, expected);
  EXPECT_TRUE(run.outputs() == clean.outputs());

  std::vector<Message> burst = input;
  const std::size_t at = burst.size() / 3;
  burst.insert(burst.begin() + static_cast<std::ptrdiff_t>(at), 100000, input[at - 1]);
  const NodeRun flooded(burst);
  EXPECT_EQ(flooded.node->counters().duplicate + flooded.node->counters().late, 100000);
  EXPECT_TRUE(flooded.outputs() == clean.outputs());
}

// A copy with another seq is another measurement (a restarted driver counts from 0 again).
TEST(EstimatorNodeFaults, TheSameTimeWithAnotherSeqIsNotADuplicate) {
  const auto input = as_messages(testing::make_dataset(10.0, 24));
  std::vector<Message> twice = input;
  const std::size_t at = twice.size() / 2;
  twice.insert(twice.begin() + static_cast<std::ptrdiff_t>(at),
               range_at(3, utime_of(input[at - 1]), 70.0, 1));
  twice.insert(twice.begin() + static_cast<std::ptrdiff_t>(at),
               range_at(3, utime_of(input[at - 1]), 70.0, 2));
  const NodeRun run(twice);
  EXPECT_EQ(run.node->counters().duplicate, 0);
}

// Values outside the physical limits are invalid, counted as out of range, and the run
// equals the run without those messages.
TEST(EstimatorNodeFaults, ValuesNoSensorReportsAreRejectedBeforeTheGate) {
  const auto input = as_messages(testing::make_dataset(30.0, 25));
  std::vector<Message> bad, without;
  int replaced = 0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    const Message& m = input[i];
    if (i % 97 != 50 || i < 2000) {
      bad.push_back(m);
      without.push_back(m);
      continue;
    }
    Message corrupt = m;
    if (m.channel == "SENSOR_AHRS") {
      ahrs_t a;
      a.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
      const int which = replaced % 3;
      if (which == 0) a.attitude[2] = -50.0;
      if (which == 1) a.attitude[0] = 1e9;
      if (which == 2) a.angular_rate[1] = 1e9;
      corrupt = encode(m.channel, a);
    } else if (m.channel.rfind("SENSOR_RANGE", 0) == 0) {
      range_t r;
      r.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
      r.range = -r.range;
      corrupt = encode(m.channel, r);
    } else if (m.channel == "SENSOR_DVL") {
      dvl_t v;
      v.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
      v.velocity[0] = 40.0;
      corrupt = encode(m.channel, v);
    } else {
      depth_t d;
      d.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
      d.depth = -1000.0;
      corrupt = encode(m.channel, d);
    }
    bad.push_back(corrupt);
    ++replaced;
  }
  const NodeRun run(bad), reference(without);
  EXPECT_GT(replaced, 20);
  EXPECT_EQ(run.node->counters().out_of_range, replaced);
  EXPECT_EQ(run.node->counters().invalid, replaced);
  EXPECT_TRUE(run.outputs() == reference.outputs());
}

estimator_status_t decode_status(const Message& m) {
  estimator_status_t s;
  EXPECT_EQ(s.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size())),
            static_cast<int>(m.bytes.size()));
  return s;
}

// A DVL (period 0.2 s) that stops for 3 s: the status that says so goes out as soon as
// the data clock passes 3 periods + 50 ms after its last message, and the one that says it
// is back with its first message after the gap.
TEST(EstimatorNodeFaults, AStaleSensorAndItsRecoveryAreReportedAtOnce) {
  std::string scenario = testing::kScenario;
  const std::string dvl = "dvl: {channel: SENSOR_DVL,";
  scenario.replace(scenario.find(dvl), dvl.size(), dvl + " period: 0.2,");
  const auto input = as_messages(testing::make_dataset(30.0, 26));
  std::vector<Message> gap;
  Utime last_before = 0, first_after = 0;
  for (const auto& m : input) {
    const Utime t = utime_of(m);
    if (m.channel == "SENSOR_DVL") {
      if (t >= 10000000 && t < 13000000) continue;
      if (t < 10000000) last_before = t;
      if (t >= 13000000 && first_after == 0) first_after = t;
    }
    gap.push_back(m);
  }
  NodeRun run({}, "ekf", scenario);
  Utime stale_at = -1, recovered_at = -1;
  for (const auto& m : gap) {
    const std::size_t before = run.pub.messages.size();
    run.feed(m);
    for (std::size_t i = before; i < run.pub.messages.size(); ++i) {
      if (run.pub.messages[i].channel != "STATUS_EKF") continue;
      const auto s = decode_status(run.pub.messages[i]);
      const bool dvl_stale = s.sensors[testing::kDvl].stale;
      const Utime now = run.node->core().newest();
      if (now > 5000000 && dvl_stale && stale_at < 0) {
        stale_at = now;
        EXPECT_EQ(+s.health, +estimator_status_t::HEALTH_DEGRADED);
        EXPECT_NE(s.message.find("dvl"), std::string::npos) << s.message;
      }
      if (stale_at > 0 && !dvl_stale && recovered_at < 0) recovered_at = now;
    }
  }
  const Utime timeout = 3 * 200000 + 50000;
  ASSERT_GT(stale_at, 0) << "never reported stale";
  EXPECT_GT(stale_at, last_before + timeout);
  EXPECT_LE(stale_at, last_before + timeout + 10000) << "the AHRS at 100 Hz drives the clock";
  EXPECT_EQ(recovered_at, first_after);
}

double position_error(const EstimatorNode& node, const testing::Dataset& d) {
  Estimate e;
  EXPECT_TRUE(node.core().estimate_at(node.core().fused_until(), e));
  const auto it = std::lower_bound(
      d.truth.begin(), d.truth.end(), e.utime,
      [](const testing::TruthPoint& p, Utime t) { return p.utime < t; });
  return (e.position - it->position).norm();
}

// The data clock starts again (a restarted simulator): the estimator sees every sensor
// far behind its now, takes the jump once several agree, re-initialises and tracks.
TEST(EstimatorNodeFaults, AClockThatStartsAgainRestartsTheFilterOnce) {
  const auto data = testing::make_dataset(20.0, 27);
  const auto input = as_messages(data);
  NodeRun run(input);
  ASSERT_LT(position_error(*run.node, data), 1.0);
  for (const auto& m : input) run.feed(m);
  EXPECT_EQ(run.node->core().clock_jumps(), 1);
  EXPECT_LT(position_error(*run.node, data), 1.0);
  EXPECT_EQ(run.node->status().clock_jumps, 1);
}

// The first message of a run is the bad one: the healthy sensors outvote it.
TEST(EstimatorNodeFaults, ABadFirstMessageIsOutvotedByTheOtherSensors) {
  const auto data = testing::make_dataset(20.0, 28);
  std::vector<Message> input = as_messages(data);
  input.insert(input.begin(), range_at(4, 1000000000000, 80.0));
  const NodeRun run(input);
  EXPECT_EQ(run.node->core().clock_jumps(), 1);
  EXPECT_TRUE(run.node->core().initialized());
  EXPECT_LT(position_error(*run.node, data), 1.0);
}

}  // namespace
}  // namespace kfloc::estimator

namespace kfloc::estimator {
namespace {

// An estimator started (or restarted) in the middle of a run: INITIALIZING until the
// position is known to converged_position_sigma, then OK; its first estimates carry the
// large initial covariance.
TEST(EstimatorNodeFaults, AStartedEstimatorReportsInitialisingUntilConverged) {
  const auto input = testing::as_messages(testing::make_dataset(30.0, 29));
  NodeRun run({});
  bool initialising_seen = false, ok_seen = false, ok_before_converged = false;
  double first_sigma = -1.0;
  for (std::size_t k = input.size() / 3; k < input.size(); ++k) {
    const std::size_t before = run.pub.messages.size();
    run.feed(input[k]);
    for (std::size_t i = before; i < run.pub.messages.size(); ++i) {
      const auto& m = run.pub.messages[i];
      if (m.channel == "EST_EKF" && first_sigma < 0) {
        estimate_t e;
        e.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
        first_sigma = std::sqrt(e.position_covariance[0][0] + e.position_covariance[1][1] +
                                e.position_covariance[2][2]);
      }
      if (m.channel != "STATUS_EKF") continue;
      const auto s = decode_status(m);
      if (s.health == estimator_status_t::HEALTH_INITIALIZING && run.node->core().initialized()) {
        initialising_seen = true;
        EXPECT_NE(s.message.find("converging"), std::string::npos) << s.message;
      }
      if (s.health == estimator_status_t::HEALTH_OK) {
        ok_seen = true;
        if (first_sigma > 0 && !initialising_seen) ok_before_converged = true;
      }
    }
  }
  EXPECT_GT(first_sigma, 0.25) << "the first estimate carries the initial covariance";
  EXPECT_TRUE(initialising_seen);
  EXPECT_TRUE(ok_seen);
  EXPECT_FALSE(ok_before_converged);
}

}  // namespace
}  // namespace kfloc::estimator

namespace kfloc::estimator {
namespace {

// Every EST stream is non-decreasing in utime on every path: late arrivals that rewind the
// filter, and a re-initialisation after the filter lost the track (forced here by ranges
// 20 m off for long enough that the fuser resets).
TEST(EstimatorNodeFaults, EstimatesNeverGoBackInTimeThroughRewindsAndResets) {
  const auto data = testing::make_dataset(40.0, 32);
  auto messages = testing::as_messages(data);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<Utime> delay(0, 250000);
  std::vector<std::pair<Utime, testing::Message>> arrivals;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    Message m = messages[i];
    const Utime t = data.measurements[i].utime;
    if (data.measurements[i].kind == SensorKind::Range && t > 15000000 && t < 22000000) {
      range_t r;
      r.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
      r.range += 20.0;  // the track is lost: every range rejected
      m = encode(m.channel, r);
    }
    arrivals.push_back({t + delay(rng), m});
  }
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  NodeRun run({});
  for (const auto& a : arrivals) run.feed(a.second);
  EXPECT_GE(run.node->core().resets(), 1) << "the test must exercise a re-initialisation";
  EXPECT_GT(run.node->core().rewinds(), 1000);
  Utime last = std::numeric_limits<Utime>::min();
  int estimates = 0, back = 0;
  for (const auto& m : run.pub.messages) {
    if (m.channel != "EST_EKF") continue;
    estimate_t e;
    e.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
    back += e.utime < last;
    last = std::max(last, e.utime);
    ++estimates;
  }
  EXPECT_GT(estimates, 3000);
  EXPECT_EQ(back, 0);
}

}  // namespace
}  // namespace kfloc::estimator

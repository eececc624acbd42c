#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>

#include "kfloc/innovation_t.hpp"
#include "kfloc/range_t.hpp"
#include "node_messages.hpp"

namespace kfloc::estimator {
namespace {

using testing::as_messages;
using testing::encode;
using testing::make_node;
using testing::Message;
using testing::RecordingPublisher;

TEST(EstimatorNode, PublishesEstimatesInnovationsAndStatus) {
  const auto input = as_messages(testing::make_dataset(30.0, 8));
  RecordingPublisher pub;
  auto node = make_node(pub, "ukf");
  EXPECT_EQ(node->channels().size(), 7u);
  for (const auto& m : input) {
    node->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 0);
  }
  node->flush();
  EXPECT_GT(pub.count("EST_UKF"), 1000);
  EXPECT_GT(pub.count("INNOV_UKF"), 1000);
  EXPECT_GE(pub.count("STATUS_UKF"), 50);  // 2 Hz over 30 s
  estimate_t est;
  const auto& last = *std::find_if(pub.messages.rbegin(), pub.messages.rend(),
                                   [](const Message& m) { return m.channel == "EST_UKF"; });
  ASSERT_EQ(est.decode(last.bytes.data(), 0, static_cast<int>(last.bytes.size())),
            static_cast<int>(last.bytes.size()));
  EXPECT_EQ(est.filter, "ukf");
  EXPECT_EQ(est.n, 6);
  EXPECT_EQ(est.state_names[3], "u");
  EXPECT_NEAR(est.covariance[0][1], est.covariance[1][0], 1e-15);
  // Every innovation carries the measured value it is of: each range update's is one of
  // the ranges sent at its time.
  int ranges = 0;
  for (const auto& m : pub.messages) {
    if (m.channel != "INNOV_UKF") continue;
    innovation_t inn;
    ASSERT_EQ(inn.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size())),
              static_cast<int>(m.bytes.size()));
    ASSERT_EQ(inn.measurement.size(), static_cast<std::size_t>(inn.nz));
    if (inn.sensor.rfind("range", 0) != 0) continue;
    const auto sent = std::find_if(input.begin(), input.end(), [&](const Message& in) {
      range_t r;
      return in.channel == "SENSOR_RANGE" + inn.sensor.substr(5) &&
             r.decode(in.bytes.data(), 0, static_cast<int>(in.bytes.size())) > 0 &&
             r.utime == inn.utime && r.range == inn.measurement[0];
    });
    EXPECT_NE(sent, input.end()) << inn.sensor << " at " << inn.utime;
    ++ranges;
  }
  EXPECT_GT(ranges, 1000);
  const auto status = node->status();
  EXPECT_EQ(+status.health, +estimator_status_t::HEALTH_OK) << status.message;
  EXPECT_EQ(status.num_sensors, 7);
  EXPECT_GT(status.sensors[testing::kRange1].fused_count, 250);
}

// A clone is the estimator in the same state (the fuzz harness starts every input from a
// clone of one built estimator): a node on a clone of a fresh core publishes byte for byte
// what a node on a newly built core publishes (but the wall-clock latency in its status), and a
// clone taken halfway holds the state.
TEST(EstimatorNode, CloneOfTheCoreContinuesExactlyAsTheOriginal) {
  for (const std::string algorithm : {"ekf", "ukf"}) {
    const auto input = as_messages(testing::make_dataset(10.0, 5));
    const auto scenario = Config::parse(testing::kScenario, "test-scenario");
    const auto options = read_node_options(scenario.child("estimator"), algorithm);
    const auto built = make_estimator(scenario, algorithm);
    const auto fresh_copy = built->clone();
    RecordingPublisher pub_built, pub_clone;
    EstimatorNode from_built(make_estimator(scenario, algorithm), options, pub_built);
    EstimatorNode from_clone(fresh_copy->clone(), options, pub_clone);
    for (const auto& m : input) {
      from_built.on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 0);
      from_clone.on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 0);
    }
    ASSERT_GT(pub_built.messages.size(), 1000u);
    ASSERT_EQ(pub_built.messages.size(), pub_clone.messages.size()) << algorithm;
    for (std::size_t i = 0; i < pub_built.messages.size(); ++i) {
      ASSERT_EQ(pub_built.messages[i].channel, pub_clone.messages[i].channel) << i;
      // A status carries the measured processing latency (wall time): the rest is compared.
      if (pub_built.messages[i].channel.rfind("STATUS_", 0) == 0) continue;
      const auto& x = pub_built.messages[i].bytes;
      const auto& y = pub_clone.messages[i].bytes;
      std::size_t first = 0;
      while (first < x.size() && first < y.size() && x[first] == y[first]) ++first;
      ASSERT_EQ(x, y) << algorithm << " message " << i << " on " << pub_built.messages[i].channel
                      << ", first difference at byte " << first;
    }
    // Halfway: the copy holds the original's state.
    const auto half = input.size() / 2;
    RecordingPublisher pub_a;
    EstimatorNode node_a(make_estimator(scenario, algorithm), options, pub_a);
    for (std::size_t i = 0; i < half; ++i) {
      node_a.on_message(input[i].channel, input[i].bytes.data(),
                        static_cast<int>(input[i].bytes.size()), 0);
    }
    const auto b = node_a.core().clone();
    EXPECT_EQ(b->newest(), node_a.core().newest());
    EXPECT_EQ(b->fused_until(), node_a.core().fused_until());
    EXPECT_EQ(b->initialized(), node_a.core().initialized());
    Estimate ea, eb;
    ASSERT_TRUE(node_a.core().estimate_at(node_a.core().fused_until(), ea));
    ASSERT_TRUE(b->estimate_at(b->fused_until(), eb));
    EXPECT_EQ(ea.x, eb.x);
    EXPECT_EQ(ea.P, eb.P);
    EXPECT_EQ(b->rewinds(), node_a.core().rewinds());
  }
}

// Garbage bytes and non-finite values are counted and dropped; the estimate stays finite.
TEST(EstimatorNode, MalformedAndNonFiniteMessagesAreCountedAndDropped) {
  const auto input = as_messages(testing::make_dataset(20.0, 9));
  RecordingPublisher pub;
  auto node = make_node(pub, "ekf");
  for (const auto& m : input) {
    node->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 0);
  }
  const std::uint8_t garbage[7] = {1, 2, 3, 4, 5, 6, 7};
  node->on_message("SENSOR_RANGE2", garbage, sizeof(garbage), 0);
  range_t nan_range{};
  nan_range.utime = node->core().newest();
  nan_range.beacon_id = 2;
  nan_range.range = std::numeric_limits<double>::quiet_NaN();
  const auto bad = encode("SENSOR_RANGE2", nan_range);
  node->on_message(bad.channel, bad.bytes.data(), static_cast<int>(bad.bytes.size()), 0);
  node->flush();
  EXPECT_EQ(node->counters().malformed, 1);
  EXPECT_EQ(node->counters().invalid, 1);
  Estimate e;
  ASSERT_TRUE(node->core().estimate_at(node->core().fused_until(), e));
  EXPECT_TRUE(e.x.allFinite() && e.P.allFinite());
}

// Same inputs, same outputs: what replay relies on to reproduce a live run.
TEST(EstimatorNode, SameInputsGiveIdenticalOutputs) {
  const auto input = as_messages(testing::make_dataset(20.0, 10));
  RecordingPublisher a, b;
  auto na = make_node(a, "ekf");
  auto nb = make_node(b, "ekf");
  for (const auto& m : input) {
    na->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 1);
    nb->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 999);
  }
  // The status carries wall-clock latency and INPUTS the receive times: compare the rest.
  const auto wall_free = [](const std::vector<Message>& all) {
    std::vector<Message> out;
    for (const auto& m : all) {
      if (m.channel != "STATUS_EKF" && m.channel != "INPUTS_EKF") out.push_back(m);
    }
    return out;
  };
  const auto ea = wall_free(a.messages), eb = wall_free(b.messages);
  EXPECT_GT(ea.size(), 500u);
  EXPECT_TRUE(ea == eb);
}

}  // namespace
}  // namespace kfloc::estimator

namespace kfloc::estimator {
namespace {

// Every key of the estimator section is read whichever filter runs: an EKF-only process
// must not reject the UKF settings as unknown, and a misspelt key must still be caught.
TEST(EstimatorConfig, EitherFilterAcceptsTheWholeSectionAndRejectsTypos) {
  for (const std::string algorithm : {"ekf", "ukf"}) {
    const auto scenario = Config::parse(testing::kScenario, "test-scenario");
    auto core = make_estimator(scenario, algorithm);
    read_node_options(scenario.child("estimator"), algorithm);
    EXPECT_NO_THROW(scenario.child("estimator").finish()) << algorithm;
  }
  std::string typo = testing::kScenario;
  typo.replace(typo.find("lag: 0.3"), 8, "lagg: 0.3");
  const auto scenario = Config::parse(typo, "typo.yaml");
  auto core = make_estimator(scenario, "ekf");
  try {
    scenario.child("estimator").finish();
    FAIL() << "unknown key not reported";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("typo.yaml:"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("unknown key 'estimator.lagg'"), std::string::npos);
  }
}

}  // namespace
}  // namespace kfloc::estimator

namespace kfloc::estimator {
namespace {

// On a vehicle utime is the wall clock in epoch microseconds (docs/vehicle.md): the same
// data 57 years later gives the same estimates, only their utime shifted.
TEST(EstimatorNode, EpochTimeMessagesGiveTheSameEstimates) {
  auto data = testing::make_dataset(30.0, 12);
  RecordingPublisher from_zero, from_epoch;
  auto a = make_node(from_zero, "ekf");
  for (const auto& m : as_messages(data)) {
    a->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 0);
  }
  constexpr Utime kEpoch = 1'800'000'000'000'000;  // 2027-01-15, a whole number of seconds
  for (auto& m : data.measurements) m.utime += kEpoch;
  auto b = make_node(from_epoch, "ekf");
  for (const auto& m : as_messages(data)) {
    b->on_message(m.channel, m.bytes.data(), static_cast<int>(m.bytes.size()), 0);
  }
  std::vector<estimate_t> ea, eb;
  for (const auto* pub : {&from_zero, &from_epoch}) {
    auto& out = pub == &from_zero ? ea : eb;
    for (const auto& m : pub->messages) {
      if (m.channel != "EST_EKF") continue;
      estimate_t e;
      e.decode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
      out.push_back(e);
    }
  }
  ASSERT_GT(ea.size(), 1000u);
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i) {
    ASSERT_EQ(eb[i].utime, ea[i].utime + kEpoch) << i;
    ASSERT_EQ(eb[i].state, ea[i].state) << i;
  }
  EXPECT_TRUE(b->core().initialized());
  EXPECT_EQ(+b->status().health, +estimator_status_t::HEALTH_OK);
}

}  // namespace
}  // namespace kfloc::estimator

namespace kfloc::estimator {
namespace {

estimator_status_t last_status(const RecordingPublisher& pub) {
  const auto it = std::find_if(pub.messages.rbegin(), pub.messages.rend(),
                               [](const Message& m) { return m.channel == "STATUS_EKF"; });
  estimator_status_t s;
  EXPECT_NE(it, pub.messages.rend());
  s.decode(it->bytes.data(), 0, static_cast<int>(it->bytes.size()));
  return s;
}

TEST(EstimatorNode, InputSilenceIsReportedAndTheFirstInputAfterItToo) {
  const auto input = as_messages(testing::make_dataset(20.0, 13));
  RecordingPublisher pub;
  auto node = make_node(pub, "ekf");
  for (std::size_t i = 0; i + 1 < input.size(); ++i) {
    node->on_message(input[i].channel, input[i].bytes.data(),
                     static_cast<int>(input[i].bytes.size()), 0);
  }
  ASSERT_EQ(+last_status(pub).health, +estimator_status_t::HEALTH_OK);
  node->on_idle(2.5);
  const auto idle = last_status(pub);
  EXPECT_EQ(+idle.health, +estimator_status_t::HEALTH_DEGRADED);
  EXPECT_EQ(idle.message, "no accepted input for 2.5 s");
  for (const auto& a : idle.sensors) EXPECT_TRUE(a.stale) << a.sensor;
  // Input resumes 5 s of data time later with the depth sensor only.
  const std::size_t before = pub.messages.size();
  depth_t d{};
  d.utime = node->core().newest() + 5'000'000;
  d.seq = 999999;
  d.depth = 10.0;
  const auto resumed = encode("SENSOR_DEPTH", d);
  // (5 s of wall time passed too: the data clock takes the step, docs/estimator-inputs.md.)
  node->on_message(resumed.channel, resumed.bytes.data(), static_cast<int>(resumed.bytes.size()),
                   5'000'000);
  // Reported with the message that brought it, not at the next tick: depth fresh, the sensors
  // still silent stale.
  ASSERT_GT(pub.messages.size(), before);
  const auto back = last_status(pub);
  EXPECT_GT(back.seq, idle.seq);
  for (const auto& a : back.sensors) EXPECT_EQ(a.stale != 0, a.sensor != "depth") << a.sensor;
}

}  // namespace
}  // namespace kfloc::estimator

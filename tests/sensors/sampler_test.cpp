// A sensor end to end (SensorSampler), the driver node over memq://, and the batch
// generator's reproducibility.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

#include "kfloc/depth_t.hpp"
#include "kfloc/scenario/underwater_vehicle.hpp"
#include "kfloc/sensor_noise_t.hpp"
#include "kfloc/sensors/batch_generator.hpp"
#include "kfloc/sensors/driver_node.hpp"
#include "kfloc/sensors/messages.hpp"
#include "kfloc/sensors/sensor_models.hpp"
#include "kfloc/sensors/sensor_sampler.hpp"
#include "kfloc/usbl_t.hpp"

using namespace kfloc;
using namespace kfloc::scenario;
using namespace kfloc::sensors;

namespace {
std::string source_dir() {
  const char* dir = std::getenv("KFLOC_SOURCE_DIR");
  return dir != nullptr ? dir : KFLOC_TEST_SOURCE_DIR;
}

Scenario underwater_scenario(double duration = 20.0, long long seed = 1) {
  Scenario s = load_scenario(source_dir() + "/config/underwater.yaml");
  s.duration = duration;
  s.seed = static_cast<std::uint64_t>(seed);
  return s;
}

// The sensor `name` of `s`, to change one parameter (Scenario::sensor is read-only).
SensorParams& params_of(Scenario& s, const std::string& name) {
  for (auto& p : s.sensors) {
    if (p.name == name) return p;
  }
  throw std::invalid_argument("no sensor " + name);
}

std::vector<TruthState> truth_run(const Scenario& s, int steps) {
  UnderwaterVehicle vehicle(s.mission, s.truth_step);
  std::vector<TruthState> out;
  for (int k = 0; k < steps; ++k) {
    out.push_back(vehicle.state());
    vehicle.step();
  }
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The published measurements out of push_truth's one-per-instant output.
std::vector<Measurement> measured_only(const std::vector<Measurement>& all) {
  std::vector<Measurement> out;
  for (const auto& m : all) {
    if (m.outcome == SampleOutcome::Measured) out.push_back(m);
  }
  return out;
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/kfloc_" + name + "_" + std::to_string(::getpid()) + ".lcmlog";
}
}  // namespace

TEST(SensorSampler, MeasurementsAtJitteredInstantsWithTimeOfFlightLatency) {
  const Scenario s = underwater_scenario();
  SensorSampler range(s, "range2");
  std::vector<Measurement> out;
  std::vector<Measurement> all;
  for (const auto& t : truth_run(s, 1001)) range.push_truth(t, all);  // 10 s
  out = measured_only(all);
  ASSERT_GT(out.size(), 90u);
  const Eigen::Vector3d beacon = s.beacon(2).position;
  for (std::size_t i = 1; i < out.size(); ++i) {
    EXPECT_GT(out[i].utime, out[i - 1].utime);
    EXPECT_GT(out[i].seq, out[i - 1].seq);
    EXPECT_NE(out[i].utime % 100000, 0) << "instants are jittered, off the 0.1 s grid";
    EXPECT_NEAR(out[i].latency, out[i].clean[0] / s.sound_speed, 1e-12);
    EXPECT_EQ(out[i].publish_utime, out[i].utime + to_utime(out[i].latency));
    EXPECT_LE(out[i].clean[0], (beacon - s.mission.start_position).norm() + 11.0);
    EXPECT_NEAR(out[i].noise.error[0], out[i].noise.measured[0] - out[i].clean[0], 1e-12);
  }
}

// The USBL measures (slant range, azimuth, elevation) from the ship's transceiver with the
// time of flight on top of its constant latency, and publishes the position they give with
// the transceiver (noise-free, the true position).
TEST(SensorSampler, UsblPublishesThePositionItsSphericalMeasurementGives) {
  Scenario s = underwater_scenario();
  const Eigen::Vector3d transceiver = s.anchor_position(s.sensor("usbl"));
  const auto truth = truth_run(s, 2001);  // 20 s
  const Eigen::VectorXd clean = clean_measurement(SensorKind::usbl, truth[500], transceiver);
  EXPECT_LT((transceiver + usbl_offset(clean[0], clean[1], clean[2]) - truth[500].position).norm(), 1e-12);
  EXPECT_NEAR(clean[0], (truth[500].position - transceiver).norm(), 1e-12);

  SensorSampler usbl(s, "usbl");
  std::vector<Measurement> all;
  for (const auto& t : truth) usbl.push_truth(t, all);
  const std::vector<Measurement> out = measured_only(all);
  ASSERT_GE(out.size(), 15u);
  for (const auto& m : out) {
    EXPECT_NEAR(m.latency, 0.25 + m.clean[0] / s.sound_speed, 1e-12);
    EXPECT_EQ(m.anchor, transceiver);
    usbl_t msg;
    const EncodedMessage e = encode_measurement(m);
    ASSERT_EQ(e.channel, "SENSOR_USBL");
    ASSERT_EQ(msg.decode(e.bytes.data(), 0, static_cast<int>(e.bytes.size())),
              static_cast<int>(e.bytes.size()));
    const Eigen::Vector3d published(msg.position[0], msg.position[1], msg.position[2]);
    const Eigen::VectorXd& z = m.noise.measured;
    EXPECT_LT((published - transceiver - usbl_offset(z[0], z[1], z[2])).norm(), 1e-9);
    EXPECT_EQ(Eigen::Vector3d(msg.transceiver[0], msg.transceiver[1], msg.transceiver[2]), transceiver);
  }
}

TEST(SensorSampler, ConstantLatencyDelaysEveryPublication) {
  // The datasheet DVL's 20 ms: each sample is published that long after its instant (the
  // measurement keeps its own time), so the estimator sees it late by exactly the latency.
  Scenario s = underwater_scenario();
  params_of(s, "dvl").latency = 0.02;
  SensorSampler dvl(s, "dvl");
  std::vector<Measurement> all;
  for (const auto& t : truth_run(s, 501)) dvl.push_truth(t, all);  // 5 s
  const std::vector<Measurement> out = measured_only(all);
  ASSERT_GT(out.size(), 20u);
  for (const auto& m : out) {
    EXPECT_DOUBLE_EQ(m.latency, 0.02);
    EXPECT_EQ(m.publish_utime, m.utime + 20000);
  }
}

TEST(SensorSampler, AProcessJoiningLateProducesTheSameSamples) {
  // Instant i of a sensor is the same whenever its process started: the streams
  // advance once per instant, truth or not.
  const Scenario s = underwater_scenario();
  const auto truth = truth_run(s, 2000);
  SensorSampler early(s, "dvl"), late(s, "dvl");
  std::vector<Measurement> a, b;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    early.push_truth(truth[k], a);
    if (k >= 750) late.push_truth(truth[k], b);
  }
  for (const auto& m : b) EXPECT_GE(m.utime, truth[750].utime);
  const std::size_t all_late = b.size();
  a = measured_only(a);
  b = measured_only(b);
  ASSERT_GT(b.size(), 40u);
  // Instants 0.2 .. 7.4 s came before the process joined: drawn, not handed out.
  EXPECT_EQ(late.counters().before_start, 37);
  EXPECT_EQ(late.counters().no_truth, 0);
  EXPECT_EQ(static_cast<std::int64_t>(all_late),
            late.counters().instants - late.counters().before_start);
  std::size_t matched = 0;
  for (const auto& m : b) {
    for (const auto& n : a) {
      if (n.seq != m.seq) continue;
      EXPECT_EQ(n.utime, m.utime);
      EXPECT_EQ(n.noise.measured, m.noise.measured);
      ++matched;
    }
  }
  EXPECT_EQ(matched, b.size());
}

TEST(SensorSampler, DropoutsShowAsSequenceGapsAndBadTruthIsCounted) {
  Scenario s = underwater_scenario();
  params_of(s, "depth").dropout_probability = 0.2;
  SensorSampler depth(s, "depth");
  std::vector<Measurement> out;
  auto truth = truth_run(s, 1000);
  scenario::TruthState bad = truth[500];
  bad.position.x() = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < truth.size(); ++k) {
    depth.push_truth(truth[k], out);
    if (k == 500) depth.push_truth(bad, out);         // non-finite
    if (k == 600) depth.push_truth(truth[100], out);  // out of order
  }
  EXPECT_EQ(depth.counters().truth_rejected, 2);
  const auto& c = depth.counters();
  EXPECT_EQ(c.instants, c.produced + c.dropped + c.no_truth + c.before_start);
  // Every instant comes out, with what became of it (SIM_NOISE annotates each).
  ASSERT_EQ(static_cast<std::int64_t>(out.size()), c.instants);
  std::int64_t dropouts = 0, missing_truth = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].seq, static_cast<std::int64_t>(i) + out.front().seq);
    dropouts += out[i].outcome == SampleOutcome::Dropout;
    missing_truth += out[i].outcome == SampleOutcome::NoTruth;
  }
  EXPECT_EQ(dropouts, c.dropped);
  EXPECT_EQ(missing_truth, c.no_truth);
  out = measured_only(out);
  std::int64_t gaps = 0;
  for (std::size_t i = 1; i < out.size(); ++i) gaps += out[i].seq - out[i - 1].seq - 1;
  EXPECT_EQ(gaps + (out.front().seq), c.dropped);
  // ~500 instants at p = 0.2: 100 +- 5 sigma (sigma = sqrt(500 * 0.2 * 0.8) = 9).
  EXPECT_NEAR(static_cast<double>(c.dropped), 0.2 * c.instants, 5 * 9.0);
}

TEST(DriverNode, PublishesMeasurementsAndNoiseAndDropsMalformedTruth) {
  const Scenario s = underwater_scenario();
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  DriverNode node(lcm, s, "depth");
  std::vector<depth_t> depths;
  std::vector<sensor_noise_t> noise;
  struct Collector {
    std::vector<depth_t>* depths;
    std::vector<sensor_noise_t>* noise;
    void on_depth(const lcm::ReceiveBuffer*, const std::string&, const depth_t* m) {
      depths->push_back(*m);
    }
    void on_noise(const lcm::ReceiveBuffer*, const std::string&, const sensor_noise_t* m) {
      noise->push_back(*m);
    }
  } collector{&depths, &noise};
  lcm.subscribe("SENSOR_DEPTH", &Collector::on_depth, &collector);
  lcm.subscribe("SIM_NOISE_DEPTH", &Collector::on_noise, &collector);

  const auto truth = truth_run(s, 101);  // 1 s
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const truth_t msg = to_message(truth[k]);
    lcm.publish(kTruthChannel, &msg);
    if (k == 50) {
      const char garbage[] = "not a truth_t";
      lcm.publish(kTruthChannel, garbage, sizeof garbage);
      truth_t nan = msg;
      nan.velocity_world[1] = std::numeric_limits<double>::infinity();
      lcm.publish(kTruthChannel, &nan);
    }
    while (lcm.handleTimeout(0) > 0) {
    }
  }
  EXPECT_EQ(node.counters().truth_malformed, 2);
  ASSERT_EQ(depths.size(), noise.size());
  EXPECT_NEAR(static_cast<double>(depths.size()), 50.0, 1.0);  // 50 Hz for 1 s
  for (std::size_t i = 0; i < depths.size(); ++i) {
    EXPECT_EQ(depths[i].utime, noise[i].utime);
    EXPECT_EQ(depths[i].seq, noise[i].seq);
    EXPECT_EQ(noise[i].sensor, "depth");
    EXPECT_DOUBLE_EQ(noise[i].measured[0], depths[i].depth);
    EXPECT_NEAR(noise[i].error[0], depths[i].depth - noise[i].clean[0], 1e-12);
  }
}

TEST(BatchGenerator, SameSeedGivesByteIdenticalLogsAndAnotherSeedDiffers) {
  const std::string a = temp_path("a"), b = temp_path("b"), c = temp_path("c");
  const BatchResult ra = generate_batch_log(underwater_scenario(20.0, 5), a);
  generate_batch_log(underwater_scenario(20.0, 5), b);
  generate_batch_log(underwater_scenario(20.0, 6), c);
  const std::string la = slurp(a), lb = slurp(b), lc = slurp(c);
  ASSERT_GT(la.size(), 100000u);
  EXPECT_TRUE(la == lb) << "same seed, different bytes";
  EXPECT_FALSE(la == lc) << "different seeds, same bytes";
  EXPECT_EQ(ra.per_channel.at("SIM_TRUTH"), 2001);
  EXPECT_EQ(ra.per_channel.at("SIM_SCENARIO"), 21);
  EXPECT_NEAR(static_cast<double>(ra.per_channel.at("SENSOR_AHRS")), 2000.0, 2.0);
  EXPECT_EQ(ra.per_channel.at("SENSOR_RANGE3"), ra.per_channel.at("SIM_NOISE_RANGE3"));

  // Events in publication order, first the scenario at t = 0.
  lcm::LogFile log(a, "r");
  const lcm::LogEvent* e = log.readNextEvent();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->channel, "SIM_SCENARIO");
  EXPECT_EQ(e->timestamp, 0);
  std::int64_t last = 0, count = 1;
  while ((e = log.readNextEvent()) != nullptr) {
    EXPECT_GE(e->timestamp, last);
    last = e->timestamp;
    if (e->channel == "SIM_NOISE_RANGE1") {
      sensor_noise_t n;
      ASSERT_EQ(n.decode(e->data, 0, e->datalen), e->datalen);
      EXPECT_EQ(e->timestamp, n.utime + to_utime(n.latency));  // published after the flight
    }
    ++count;
  }
  EXPECT_EQ(count, ra.events);
  for (const auto& p : {a, b, c}) std::remove(p.c_str());
}

// The sensors layer's table of kinds: every kind of the scenario's list publishes a message
// and is measured either by a clean model (and the noise channel) or by a source of its own.
TEST(SensorKinds, EachKindHasAMessageAndEitherACleanModelOrASource) {
  for (std::size_t i = 0; i < kSensorKindCount; ++i) {
    const auto kind = static_cast<SensorKind>(i);
    const SensorKindModel& model = kind_model(kind);
    EXPECT_NE(model.encode, nullptr) << kind_name(kind);
    EXPECT_NE(model.clean == nullptr, model.make_source == nullptr) << kind_name(kind);
  }
}

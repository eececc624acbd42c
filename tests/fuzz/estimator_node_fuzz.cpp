// Fuzz harness: an estimator node (underwater or indoor, EKF or UKF) fed a plausible start
// (so that the filter is initialised and the deep paths run) and then a sequence of
// structured messages on every channel: times raw (any int64) or as steps from the last,
// values near plausible or raw bits (NaN, Inf, huge), and raw garbage bytes. Every output
// must decode, every estimate must be finite, and the number of messages published must
// stay bounded by the input (no loop on a bound taken from a message). Each input runs on a
// fresh copy of an estimator built once per process (variant() below), so inputs stay
// independent and a crash input replays alone.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "fuzz_reader.hpp"
#include "kfloc/ahrs_t.hpp"
#include "kfloc/common/clock.hpp"
#include "kfloc/depth_t.hpp"
#include "kfloc/dvl_t.hpp"
#include "kfloc/estimate_t.hpp"
#include "kfloc/estimator/estimator_node.hpp"
#include "kfloc/lrf_scan_t.hpp"
#include "kfloc/range_t.hpp"
#include "kfloc/wheel_odometry_t.hpp"
#include "synthetic_underwater.hpp"

namespace {

using kfloc::Utime;
using kfloc::fuzz::FuzzReader;

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "finding: %s\n", what);
  std::abort();
}

class CheckingPublisher final : public kfloc::estimator::Publisher {
 public:
  void publish(const std::string& channel, const void* data, int size) override {
    ++published;
    if (channel.rfind("EST_", 0) != 0) return;
    kfloc::estimate_t e;
    if (e.decode(data, 0, size) != size) finding("an estimate that does not decode");
    for (double v : e.state) {
      if (!std::isfinite(v)) finding("a non-finite estimate");
    }
    for (const auto& row : e.covariance) {
      for (double v : row) {
        if (!std::isfinite(v)) finding("a non-finite covariance");
      }
    }
  }
  long published = 0;
};

template <typename T>
void send(kfloc::estimator::EstimatorNode& node, const std::string& channel, const T& msg) {
  std::string bytes(static_cast<std::size_t>(msg.getEncodedSize()), '\0');
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  node.on_message(channel, bytes.data(), static_cast<int>(bytes.size()), 0);
}

// The estimator section with the smallest horizon (16): a fresh copy per input then costs
// 64 times less, and a full horizon (which shrinks) is reached far more often.
std::string with_small_horizon(std::string text) {
  const std::string section = "\nestimator:\n";
  const auto at = text.find(section);
  if (at != std::string::npos) text.insert(at + section.size(), "  horizon_capacity: 16\n");
  return text;
}

const std::string& indoor_scenario() {
  static const std::string text = [] {
    std::ifstream in(std::string(KFLOC_SOURCE_DIR) + "/config/indoor.yaml");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  return text;
}

// Ranges from (0, 0, 5) to the test scenario's beacons.
double range_to(int beacon) {
  static const double b[4][3] = {{-60, -60, 30}, {60, -60, 32}, {60, 60, 28}, {-60, 60, 35}};
  const auto& p = b[(beacon - 1) & 3];
  return std::sqrt(p[0] * p[0] + p[1] * p[1] + (p[2] - 5) * (p[2] - 5));
}

void fuzz_underwater(kfloc::estimator::EstimatorNode& node, FuzzReader& in, Utime& t) {
  kfloc::ahrs_t a{};
  kfloc::depth_t d{};
  kfloc::dvl_t v{};
  kfloc::range_t r{};
  const auto kind = in.take<std::uint8_t>() % 9;
  switch (kind) {
    case 0:
      a.utime = t;
      a.seq = in.take<std::int8_t>();
      for (int k = 0; k < 3; ++k) a.attitude[k] = in.value(0.0, 0.05);
      for (int k = 0; k < 3; ++k) a.angular_rate[k] = in.value(0.0, 0.05);
      send(node, "SENSOR_AHRS", a);
      break;
    case 1:
      v.utime = t;
      v.seq = in.take<std::int8_t>();
      for (int k = 0; k < 3; ++k) v.velocity[k] = in.value(0.0, 0.05);
      v.bottom_lock = in.take<std::uint8_t>() != 0;
      send(node, "SENSOR_DVL", v);
      break;
    case 2:
      d.utime = t;
      d.seq = in.take<std::int8_t>();
      d.depth = in.value(5.0, 0.1);
      send(node, "SENSOR_DEPTH", d);
      break;
    case 3: case 4: case 5: case 6: {
      const int beacon = kind - 2;
      r.utime = t;
      r.seq = in.take<std::int8_t>();
      r.beacon_id = in.take<std::uint8_t>() < 240 ? beacon : in.take<std::int8_t>();
      r.range = in.value(range_to(beacon), 0.1);
      send(node, "SENSOR_RANGE" + std::to_string(beacon), r);
      break;
    }
    case 7: {  // raw bytes on a real channel
      static const char* channels[] = {"SENSOR_AHRS", "SENSOR_DVL", "SENSOR_DEPTH", "SENSOR_RANGE1"};
      const std::string bytes = in.bytes(64);
      node.on_message(channels[in.take<std::uint8_t>() & 3], bytes.data(),
                      static_cast<int>(bytes.size()), 0);
      break;
    }
    default: {
      const std::string bytes = in.bytes(16);
      node.on_message("SOMETHING_ELSE", bytes.data(), static_cast<int>(bytes.size()), 0);
    }
  }
}

void fuzz_indoor(kfloc::estimator::EstimatorNode& node, FuzzReader& in, Utime& t) {
  const auto kind = in.take<std::uint8_t>() % 4;
  if (kind == 0 || kind == 1) {
    kfloc::wheel_odometry_t o{};
    o.utime = t;
    o.seq = in.take<std::int8_t>();
    o.dt = in.value(0.02, 0.002);
    o.delta_left = in.value(0.02, 0.002);
    o.delta_right = in.value(0.02, 0.002);
    o.velocity = in.value(1.0, 0.05);
    o.yaw_rate = in.value(0.0, 0.05);
    send(node, "SENSOR_ODOMETRY", o);
  } else if (kind == 2) {
    kfloc::lrf_scan_t s{};
    s.utime = t;
    s.seq = in.take<std::int8_t>();
    s.num_observations = in.take<std::uint8_t>() % 8;
    for (int k = 0; k < s.num_observations; ++k) {
      kfloc::landmark_observation_t o{};
      o.landmark_id = in.take<std::int8_t>() % 20;
      o.range = in.value(5.0, 0.2);
      o.bearing = in.value(0.0, 0.05);
      s.observations.push_back(o);
    }
    send(node, "SENSOR_LRF", s);
  } else {
    const std::string bytes = in.bytes(64);
    node.on_message(in.take<std::uint8_t>() & 1 ? "SENSOR_LRF" : "SENSOR_ODOMETRY",
                    bytes.data(), static_cast<int>(bytes.size()), 0);
  }
}

// The four estimators (underwater or indoor, EKF or UKF), built once per process: each
// input starts from a fresh copy of one (EstimatorCore::clone, a copy of the horizon), so
// inputs stay independent and reproducible while the building (config reading, model set-up,
// chi-square quantiles) is paid once instead of per input.
struct Variant {
  std::unique_ptr<kfloc::estimator::EstimatorCore> core;
  kfloc::estimator::NodeOptions options;
};

const Variant& variant(bool indoor, bool ukf) {
  using Variants = std::array<std::array<Variant, 2>, 2>;  // [indoor][ukf]
  static const Variants variants = [] {
    const auto underwater = kfloc::Config::parse(
        with_small_horizon(kfloc::estimator::testing::kScenario), "fuzz-underwater");
    const auto in_door = kfloc::Config::parse(with_small_horizon(indoor_scenario()), "indoor.yaml");
    auto make = [](const kfloc::Config& config, const char* algorithm) {
      return Variant{kfloc::estimator::make_estimator(config, algorithm),
                     kfloc::estimator::read_node_options(config.child("estimator"), algorithm)};
    };
    Variants v;
    v[0][0] = make(underwater, "ekf");
    v[0][1] = make(underwater, "ukf");
    v[1][0] = make(in_door, "ekf");
    v[1][1] = make(in_door, "ukf");
    return v;
  }();
  return variants[indoor][ukf];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzReader in(data, size);
  const auto setup = in.take<std::uint8_t>();
  const bool indoor = setup & 1;
  const bool ukf = setup & 2;
  CheckingPublisher pub;
  const Variant& v = variant(indoor, ukf);
  kfloc::estimator::EstimatorNode node(v.core->clone(), v.options, pub);

  Utime t = 1000000;
  if (!indoor) {  // a plausible start: attitude, depth and three ranges initialise the filter
    kfloc::ahrs_t a{};
    a.utime = t;
    send(node, "SENSOR_AHRS", a);
    kfloc::depth_t d{};
    d.utime = t;
    d.depth = 5.0;
    send(node, "SENSOR_DEPTH", d);
    for (int b = 1; b <= 3; ++b) {
      kfloc::range_t r{};
      r.utime = t + b;
      r.beacon_id = b;
      r.range = range_to(b);
      send(node, "SENSOR_RANGE" + std::to_string(b), r);
    }
  }
  long messages = 5;
  for (int record = 0; record < 512 && !in.empty(); ++record, ++messages) {
    // Time: mostly a step from the last one (-32..223 ms), sometimes any int64 at all.
    const auto mode = in.take<std::uint8_t>();
    if (mode < 8) {
      t = in.take<std::int64_t>();
    } else {
      // Saturating: after a raw time near the int64 limits a step must not overflow here.
      t = kfloc::saturating_add(t, (static_cast<Utime>(in.take<std::uint8_t>()) - 32) * 1000);
    }
    if (indoor) {
      fuzz_indoor(node, in, t);
    } else {
      fuzz_underwater(node, in, t);
    }
  }
  node.flush();
  // Per message at most: its innovations and estimate, a few periodic estimates (the
  // catch-up is bounded) and a status.
  if (pub.published > 40 * messages + 40) finding("more output than the input allows");
  (void)node.status();
  return 0;
}

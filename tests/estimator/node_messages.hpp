#pragma once
// The estimator node's test harness: the synthetic measurements as the LCM messages the
// drivers would publish, and a publisher that records what the node sends.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kfloc/ahrs_t.hpp"
#include "kfloc/depth_t.hpp"
#include "kfloc/dvl_t.hpp"
#include "kfloc/estimator/estimator_node.hpp"
#include "kfloc/range_t.hpp"
#include "synthetic_underwater.hpp"

namespace kfloc::estimator::testing {

struct Message {
  std::string channel;
  std::vector<std::uint8_t> bytes;
  bool operator==(const Message& o) const { return channel == o.channel && bytes == o.bytes; }
};

class RecordingPublisher final : public Publisher {
 public:
  void publish(const std::string& channel, const void* data, int size) override {
    const auto* p = static_cast<const std::uint8_t*>(data);
    messages.push_back({channel, std::vector<std::uint8_t>(p, p + size)});
  }
  std::vector<Message> messages;
  int count(const std::string& channel) const {
    int n = 0;
    for (const auto& m : messages) n += m.channel == channel;
    return n;
  }
};

template <typename T>
Message encode(const std::string& channel, const T& msg) {
  Message m{channel, std::vector<std::uint8_t>(static_cast<std::size_t>(msg.getEncodedSize()))};
  msg.encode(m.bytes.data(), 0, static_cast<int>(m.bytes.size()));
  return m;
}

// The synthetic measurements as the LCM messages the drivers would publish, each channel
// numbering its messages from 0 as a driver does.
inline std::vector<Message> as_messages(const Dataset& d) {
  std::vector<Message> out;
  std::int64_t ahrs_seq = 0, dvl_seq = 0, depth_seq = 0;
  std::int64_t range_seq[8] = {};
  for (const auto& m : d.measurements) {
    switch (m.kind) {
      case SensorKind::Attitude: {
        ahrs_t a{};
        a.utime = m.utime;
        a.seq = ahrs_seq++;
        for (int k = 0; k < 3; ++k) {
          a.attitude[k] = m.z[static_cast<std::size_t>(k)];
          a.angular_rate[k] = m.z[static_cast<std::size_t>(k + 3)];
        }
        out.push_back(encode("SENSOR_AHRS", a));
        break;
      }
      case SensorKind::Velocity: {
        dvl_t v{};
        v.utime = m.utime;
        v.seq = dvl_seq++;
        v.bottom_lock = true;
        for (int k = 0; k < 3; ++k) v.velocity[k] = m.z[static_cast<std::size_t>(k)];
        out.push_back(encode("SENSOR_DVL", v));
        break;
      }
      case SensorKind::Depth: {
        depth_t dd{};
        dd.utime = m.utime;
        dd.seq = depth_seq++;
        dd.depth = m.z[0];
        out.push_back(encode("SENSOR_DEPTH", dd));
        break;
      }
      case SensorKind::Range: {
        range_t r{};
        r.utime = m.utime;
        r.seq = range_seq[m.id & 7]++;
        r.beacon_id = m.id;
        r.range = m.z[0];
        out.push_back(encode("SENSOR_RANGE" + std::to_string(m.id), r));
        break;
      }
      default:
        break;
    }
  }
  return out;
}

inline std::unique_ptr<EstimatorNode> make_node(Publisher& pub, const std::string& algorithm) {
  const auto scenario = Config::parse(kScenario, "test-scenario");
  return std::make_unique<EstimatorNode>(
      make_estimator(scenario, algorithm),
      read_node_options(scenario.child("estimator"), algorithm), pub);
}

}  // namespace kfloc::estimator::testing

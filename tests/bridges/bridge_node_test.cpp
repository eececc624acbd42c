// The bridge node: lines across reads (CR LF or LF), a line too long is garbage up to its
// newline, each message stamped receive time - latency with its channel's own seq, and every
// line counted under what became of it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "kfloc/bridges/bridge_node.hpp"

using namespace kfloc;
using namespace kfloc::bridges;

namespace {
struct Sent {
  std::string channel;
  std::vector<std::uint8_t> bytes;
};

template <typename T>
T decoded(const Sent& s) {
  T m;
  EXPECT_EQ(m.decode(s.bytes.data(), 0, static_cast<int>(s.bytes.size())),
            static_cast<int>(s.bytes.size()));
  return m;
}
}  // namespace

TEST(BridgeNode, LinesAcrossReadsAreStampedAndNumbered) {
  std::vector<Sent> sent;
  BridgeNode node(Protocol::Pd6, 0.25, [&](const std::string& c, const std::vector<std::uint8_t>& b) {
    sent.push_back({c, b});
  });
  const std::string input = ":BS,+00120,+01000,-00050,A\r\n:BS,+00000,+00500,+00000,V\n";
  for (std::size_t split = 1; split < input.size(); ++split) {  // any read boundary
    sent.clear();
    BridgeNode n(Protocol::Pd6, 0.25, [&](const std::string& c, const std::vector<std::uint8_t>& b) {
      sent.push_back({c, b});
    });
    n.on_bytes(input.data(), split, 10'000'000);
    n.on_bytes(input.data() + split, input.size() - split, 10'000'000);
    ASSERT_EQ(sent.size(), 2u) << split;
    const auto first = decoded<dvl_t>(sent[0]);
    EXPECT_EQ(sent[0].channel, "SENSOR_DVL");
    EXPECT_EQ(first.utime, 9'750'000);  // receive - 0.25 s
    EXPECT_EQ(first.seq, 0);
    EXPECT_DOUBLE_EQ(first.velocity[0], 1.0);
    EXPECT_EQ(decoded<dvl_t>(sent[1]).seq, 1);
    EXPECT_EQ(n.counters().published, 2);
  }
  (void)node;
}

TEST(BridgeNode, GarbageTooLongLinesAndAPartialLastLineAreCounted) {
  std::vector<Sent> sent;
  BridgeNode node(Protocol::Csv, 0.0, [&](const std::string& c, const std::vector<std::uint8_t>& b) {
    sent.push_back({c, b});
  }, "");
  const std::string too_long(BridgeNode::kMaxLine + 10, 'x');
  const std::string input = "depth,5.5\n\x01\x02garbage\n" + too_long + "\nrange,2,40.0\n# note\n" +
                            "range,1,30";
  node.on_bytes(input.data(), input.size(), 1'000'000);
  EXPECT_EQ(node.counters().published, 2);
  node.finish(2'000'000);  // the end of the input: the last line counts without its newline
  const auto& c = node.counters();
  EXPECT_EQ(c.published, 3);
  EXPECT_EQ(c.malformed, 1);
  EXPECT_EQ(c.too_long, 1);
  EXPECT_EQ(c.ignored, 1);
  EXPECT_EQ(c.lines, 5);  // the too-long one is not a line
  ASSERT_EQ(sent.size(), 3u);
  EXPECT_EQ(sent[0].channel, "SENSOR_DEPTH");
  EXPECT_EQ(sent[1].channel, "SENSOR_RANGE2");
  EXPECT_EQ(sent[2].channel, "SENSOR_RANGE1");
  EXPECT_EQ(decoded<range_t>(sent[2]).utime, 2'000'000);
  EXPECT_EQ(decoded<range_t>(sent[1]).seq, 0);  // each channel numbers its own messages
  EXPECT_EQ(decoded<range_t>(sent[2]).seq, 0);
}

TEST(BridgeNode, AUsblFixGoesToSensorUsblStampedWithTheLatency) {
  std::vector<Sent> sent;
  BridgeNode node(Protocol::Csv, 0.3, [&](const std::string& c, const std::vector<std::uint8_t>& b) {
    sent.push_back({c, b});
  }, "");
  const std::string line = "usbl,20.5,35.25,12,50,-40,3\n";
  node.on_bytes(line.data(), line.size(), 5'000'000);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].channel, "SENSOR_USBL");
  const auto fix = decoded<usbl_t>(sent[0]);
  EXPECT_EQ(fix.utime, 4'700'000);
  EXPECT_DOUBLE_EQ(fix.transceiver[2], 3.0);
}

TEST(BridgeNode, AChannelOverrideAndTheProtocolNames) {
  std::vector<Sent> sent;
  BridgeNode node(Protocol::Pd6, 0.0, [&](const std::string& c, const std::vector<std::uint8_t>& b) {
    sent.push_back({c, b});
  }, "SENSOR_DVL2");
  const std::string line = ":BS,+00120,+01000,-00050,A\n";
  node.on_bytes(line.data(), line.size(), 0);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].channel, "SENSOR_DVL2");
  EXPECT_EQ(protocol_named("nmea-attitude"), Protocol::NmeaAttitude);
  EXPECT_THROW(protocol_named("nmea"), std::invalid_argument);
}

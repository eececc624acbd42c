#pragma once
// A bridge without its device: bytes as they came from a serial port, pty, file or UDP
// datagram in, split into lines (across reads, CR LF or LF), parsed by the protocol, stamped
// and published as kfloc sensor messages. utime = receive time - latency: the measurement
// time on the vehicle's wall clock (docs/vehicle.md). Every line is counted under what became
// of it; nothing is dropped silently.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "kfloc/bridges/nmea_attitude.hpp"
#include "kfloc/common/clock.hpp"

namespace kfloc::bridges {

enum class Protocol { Pd6, NmeaAttitude, Csv };

// "pd6", "nmea-attitude", "csv"; throws std::invalid_argument naming the known ones.
Protocol protocol_named(const std::string& name);
const std::vector<std::string>& protocol_names();

struct BridgeCounters {
  std::int64_t lines = 0, published = 0, ignored = 0, malformed = 0, bad_checksum = 0,
               too_long = 0;
};

class BridgeNode {
 public:
  static constexpr std::size_t kMaxLine = 512;  // bytes; a longer one is garbage
  using Sink = std::function<void(const std::string& channel, const std::vector<std::uint8_t>&)>;

  // `channel`: where the messages go; empty: SENSOR_DVL / SENSOR_AHRS / SENSOR_DEPTH /
  // SENSOR_RANGE<beacon id>.
  BridgeNode(Protocol protocol, double latency_s, Sink sink, std::string channel = "");

  void on_bytes(const char* data, std::size_t size, Utime receive_utime);
  // The end of the input: a last line without its newline is still a line.
  void finish(Utime receive_utime);
  const BridgeCounters& counters() const { return counters_; }

 private:
  void on_line(std::string_view line, Utime receive_utime);

  Protocol protocol_;
  Utime latency_;
  Sink sink_;
  std::string channel_;
  NmeaAttitude nmea_;
  std::string partial_;
  bool discarding_ = false;  // inside a line that grew past kMaxLine
  std::map<std::string, std::int64_t> seq_;
  BridgeCounters counters_;
};

}  // namespace kfloc::bridges

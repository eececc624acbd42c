#include "kfloc/bridges/bridge_node.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>
#include <type_traits>

#include "kfloc/bridges/csv_lines.hpp"
#include "kfloc/bridges/pd6.hpp"
#include "kfloc/common/lcm_io.hpp"

namespace kfloc::bridges {
namespace {
std::string default_channel(const Reading& r) {
  if (std::holds_alternative<dvl_t>(r)) return "SENSOR_DVL";
  if (std::holds_alternative<ahrs_t>(r)) return "SENSOR_AHRS";
  if (std::holds_alternative<depth_t>(r)) return "SENSOR_DEPTH";
  if (std::holds_alternative<usbl_t>(r)) return "SENSOR_USBL";
  return "SENSOR_RANGE" + std::to_string(std::get<range_t>(r).beacon_id);
}
}  // namespace

const std::vector<std::string>& protocol_names() {
  static const std::vector<std::string> names{"pd6", "nmea-attitude", "csv"};
  return names;
}

Protocol protocol_named(const std::string& name) {
  if (name == "pd6") return Protocol::Pd6;
  if (name == "nmea-attitude") return Protocol::NmeaAttitude;
  if (name == "csv") return Protocol::Csv;
  throw std::invalid_argument("unknown protocol '" + name + "' (pd6, nmea-attitude, csv)");
}

BridgeNode::BridgeNode(Protocol protocol, double latency_s, Sink sink, std::string channel)
    : protocol_(protocol), latency_(to_utime(latency_s)), sink_(std::move(sink)),
      channel_(std::move(channel)) {
  partial_.reserve(kMaxLine);
}

void BridgeNode::on_bytes(const char* data, std::size_t size, Utime receive_utime) {
  for (std::size_t i = 0; i < size; ++i) {
    const char c = data[i];
    if (c == '\n') {
      if (discarding_) {
        discarding_ = false;
      } else {
        if (!partial_.empty() && partial_.back() == '\r') partial_.pop_back();
        on_line(partial_, receive_utime);
      }
      partial_.clear();
    } else if (!discarding_) {
      if (partial_.size() >= kMaxLine) {
        ++counters_.too_long;
        discarding_ = true;
        partial_.clear();
      } else {
        partial_.push_back(c);
      }
    }
  }
}

void BridgeNode::finish(Utime receive_utime) {
  if (!discarding_ && !partial_.empty()) on_bytes("\n", 1, receive_utime);
  partial_.clear();
  discarding_ = false;
}

void BridgeNode::on_line(std::string_view line, Utime receive_utime) {
  if (line.empty()) return;
  ++counters_.lines;
  ParsedLine p;
  switch (protocol_) {
    case Protocol::Pd6: p = parse_pd6(line); break;
    case Protocol::NmeaAttitude: p = nmea_.parse(line, receive_utime); break;
    case Protocol::Csv: p = parse_csv(line); break;
  }
  switch (p.status) {
    case LineStatus::Ignored: ++counters_.ignored; return;
    case LineStatus::Malformed: ++counters_.malformed; break;
    case LineStatus::BadChecksum: ++counters_.bad_checksum; break;
    case LineStatus::Parsed: break;
  }
  if (p.status != LineStatus::Parsed) {
    spdlog::debug("line dropped ({}): {}", p.why, line);
    return;
  }
  const std::string channel = channel_.empty() ? default_channel(p.reading) : channel_;
  const Utime utime = saturating_sub(receive_utime, latency_);
  std::int64_t& seq = seq_[channel];
  std::visit([&](auto msg) {
    msg.utime = utime;
    msg.seq = seq++;
    sink_(channel, encode(msg));
  }, p.reading);
  ++counters_.published;
}

}  // namespace kfloc::bridges

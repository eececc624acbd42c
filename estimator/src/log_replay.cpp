#include "kfloc/estimator/log_replay.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>
#include <utility>

#include "kfloc/common/clock.hpp"
#include "kfloc/estimator/input_replay.hpp"

namespace kfloc::estimator {

LogOrderReplay::LogOrderReplay(LogReader& in, LogPublisher& out, Nodes& nodes, bool copy_inputs)
    : in_(in), out_(out), nodes_(nodes), copy_inputs_(copy_inputs) {
  for (const auto& node : nodes_) channels_.push_back(node->channels());
}

bool LogOrderReplay::step() {
  const LogEvent* e = in_.next();
  if (e == nullptr) return false;
  out_.set_timestamp(e->timestamp);
  if (copy_inputs_) out_.publish(e->channel, e->data, e->size);
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const auto& mine = channels_[i];
    if (std::find(mine.begin(), mine.end(), e->channel) == mine.end()) continue;
    nodes_[i]->on_message(e->channel, e->data, e->size, e->timestamp);
  }
  ++events_;
  return true;
}

void LogOrderReplay::finish() {
  for (auto& node : nodes_) node->flush();
}

namespace {

// The whole log in memory (copied to the output first with `copy_inputs`). A damaged log is
// read up to the damage, which is returned to be reported after the replay, as in log order.
std::exception_ptr read_whole_log(LogReader& in, LogPublisher& out, bool copy_inputs,
                                  std::vector<LoggedEvent>& log) {
  try {
    while (const LogEvent* e = in.next()) {
      log.push_back({e->channel, e->timestamp, {e->data, e->data + e->size}});
      out.set_timestamp(e->timestamp);
      if (copy_inputs) out.publish(e->channel, e->data, e->size);
    }
  } catch (const LogError& e) {
    if (e.kind() == LogError::Kind::Io) throw;
    return std::current_exception();
  }
  return nullptr;
}

// The measurement time of a kfloc sensor message: every type starts with `int64_t utime`
// after LCM's 8-byte fingerprint (big-endian). Taken only within kMaxLatency of the event's
// log time; otherwise (a corrupt or made-up time, or bytes too short) the log time stands,
// so that the node judges such a message as the live one did.
Utime measurement_order_key(std::int64_t timestamp, const std::uint8_t* data, std::size_t size) {
  constexpr Utime kMaxLatency = 10'000'000;  // us
  if (size < 16) return timestamp;
  std::uint64_t bits = 0;
  for (std::size_t i = 8; i < 16; ++i) bits = (bits << 8) | data[i];
  const auto utime = static_cast<Utime>(bits);
  const bool plausible = utime <= saturating_add(timestamp, kMaxLatency) &&
                        utime >= saturating_sub(timestamp, kMaxLatency);
  return plausible ? utime : timestamp;
}

// The events of the nodes' input channels, for a measurement-order replay: their bytes in
// one arena (a few MB: the sensor messages, not the truth and noise records that make most
// of a simulated log), each event an index into the channel table and a slice of the arena,
// so that holding the log costs no allocation per event.
struct InputEvents {
  struct Event {
    std::size_t channel = 0;  // into `channels`
    Utime key = 0;            // measurement time (measurement_order_key)
    std::size_t offset = 0, size = 0;  // into `bytes`
  };
  std::vector<std::string> channels;
  std::vector<Event> events;
  std::vector<std::uint8_t> bytes;
};

// Reads the whole log (copied to the output first with `copy_inputs`), keeping the events
// on `channels`. A damaged log is read up to the damage, which is returned to be reported
// after the replay, as in log order.
std::exception_ptr read_inputs(LogReader& in, LogPublisher& out, bool copy_inputs,
                               InputEvents& log) {
  try {
    while (const LogEvent* e = in.next()) {
      out.set_timestamp(e->timestamp);
      if (copy_inputs) out.publish(e->channel, e->data, e->size);
      const auto& names = log.channels;
      const auto c = static_cast<std::size_t>(std::find(names.begin(), names.end(), e->channel) -
                                              names.begin());
      if (c == names.size()) continue;
      const auto size = static_cast<std::size_t>(e->size);
      log.events.push_back({c, measurement_order_key(e->timestamp, e->data, size),
                            log.bytes.size(), size});
      log.bytes.insert(log.bytes.end(), e->data, e->data + size);
    }
  } catch (const LogError& e) {
    if (e.kind() == LogError::Kind::Io) throw;
    return std::current_exception();
  }
  return nullptr;
}

}  // namespace

std::int64_t replay_in_measurement_order(LogReader& in, LogPublisher& out, Nodes& nodes,
                                         bool copy_inputs, bool (*stop)()) {
  InputEvents log;
  for (const auto& node : nodes) {
    for (const auto& c : node->channels()) {
      if (std::find(log.channels.begin(), log.channels.end(), c) == log.channels.end()) {
        log.channels.push_back(c);
      }
    }
  }
  const std::exception_ptr damage = read_inputs(in, out, copy_inputs, log);
  std::vector<std::pair<Utime, std::size_t>> order;  // (key, event), stable by event
  order.reserve(log.events.size());
  for (auto& node_ptr : nodes) {
    EstimatorNode& node = *node_ptr;
    const auto mine = node.channels();
    std::vector<bool> taken(log.channels.size());
    for (std::size_t c = 0; c < log.channels.size(); ++c) {
      taken[c] = std::find(mine.begin(), mine.end(), log.channels[c]) != mine.end();
    }
    order.clear();
    for (std::size_t i = 0; i < log.events.size(); ++i) {
      if (taken[log.events[i].channel]) order.emplace_back(log.events[i].key, i);
    }
    std::sort(order.begin(), order.end());
    for (const auto& [key, index] : order) {
      if (stop()) break;
      const auto& e = log.events[index];
      out.set_timestamp(key);
      node.on_message(log.channels[e.channel], log.bytes.data() + e.offset,
                      static_cast<int>(e.size), key);
    }
    node.flush();
  }
  if (damage) std::rethrow_exception(damage);
  return in.events();
}

std::int64_t replay_following_inputs(LogReader& in, LogPublisher& out, Nodes& nodes,
                                     bool copy_inputs, bool (*stop)()) {
  std::vector<LoggedEvent> log;
  const std::exception_ptr damage = read_whole_log(in, out, copy_inputs, log);
  for (std::size_t i = 0; i < nodes.size() && !log.empty(); ++i) {
    EstimatorNode& node = *nodes[i];
    const auto order = follow_inputs(log, node);
    spdlog::info("{}: {} inputs in {} batches; {} of them not in the log, {} in the log but "
                 "not in the record (after its last batch, or never taken)",
                 node.inputs_channel(), order.recorded, order.batches, order.missing,
                 order.unheard);
    if (!order.complete()) {
      spdlog::warn("{}: the replay cannot match the live run: {} inputs lost by the logger, {} "
                   "batches of the record lost, {} restarts of the live estimator",
                   node.inputs_channel(), order.missing, order.lost_batches, order.restarts);
    }
    for (const auto& in_order : order.events) {
      if (stop()) break;
      const auto& e = log[in_order.event];
      out.set_timestamp(e.timestamp);
      node.on_message(e.channel, e.data.data(), static_cast<int>(e.data.size()),
                      in_order.arrival);
    }
    node.flush();
  }
  if (damage) std::rethrow_exception(damage);
  return static_cast<std::int64_t>(log.size());
}

}  // namespace kfloc::estimator

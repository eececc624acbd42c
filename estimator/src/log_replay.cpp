#include "kfloc/estimator/log_replay.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>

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

std::int64_t replay_following_inputs(LogReader& in, LogPublisher& out, Nodes& nodes,
                                     bool copy_inputs, bool (*stop)()) {
  std::vector<LoggedEvent> log;
  // A damaged log is replayed up to the damage, as in log order, and then reported.
  std::exception_ptr damage;
  try {
    while (const LogEvent* e = in.next()) {
      log.push_back({e->channel, e->timestamp, {e->data, e->data + e->size}});
      out.set_timestamp(e->timestamp);
      if (copy_inputs) out.publish(e->channel, e->data, e->size);
    }
  } catch (const LogError& e) {
    if (e.kind() == LogError::Kind::Io) throw;
    damage = std::current_exception();
  }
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

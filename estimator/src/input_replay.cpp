#include "kfloc/estimator/input_replay.hpp"

#include <deque>
#include <map>
#include <stdexcept>
#include <tuple>

#include "kfloc/input_order_t.hpp"

namespace kfloc::estimator {

FollowedInputs follow_inputs(const std::vector<LoggedEvent>& log, const EstimatorNode& node) {
  using Key = std::tuple<int, Utime, std::int64_t>;
  const auto channels = node.channels();
  std::map<Key, std::deque<std::size_t>> by_key;
  std::vector<input_order_t> batches;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const LoggedEvent& e = log[i];
    const int size = static_cast<int>(e.data.size());
    if (e.channel == node.inputs_channel()) {
      input_order_t msg;
      if (msg.decode(e.data.data(), 0, size) != size) {
        throw std::runtime_error(e.channel + ": a batch that does not decode");
      }
      batches.push_back(std::move(msg));
      continue;
    }
    EstimatorNode::InputKey key;
    if (node.input_key(e.channel, e.data.data(), size, key)) {
      by_key[{key.channel, key.utime, key.seq}].push_back(i);
    }
  }
  if (batches.empty()) {
    throw std::runtime_error("the log holds no " + node.inputs_channel() +
                             ": not recorded live by an estimator of that name (or with "
                             "output.record_inputs false)");
  }
  FollowedInputs out;
  out.batches = static_cast<std::int64_t>(batches.size());
  for (std::size_t i = 1; i < batches.size(); ++i) {
    const std::int64_t step = batches[i].seq - batches[i - 1].seq;
    if (step > 1) out.lost_batches += step - 1;
    if (step <= 0) ++out.restarts;
  }
  for (const auto& b : batches) {
    for (int k = 0; k < b.n; ++k) {
      const int raw = b.channel[static_cast<std::size_t>(k)];
      ++out.recorded;
      // The live estimator's channel list is the node's, as both come from the same section.
      const auto c = static_cast<std::size_t>(raw);
      if (raw < 0 || c >= b.channels.size() || c >= channels.size() || b.channels[c] != channels[c]) {
        throw std::runtime_error(node.inputs_channel() + ": recorded for other input channels");
      }
      auto it = by_key.find({static_cast<int>(c), b.message_utime[static_cast<std::size_t>(k)],
                             b.message_seq[static_cast<std::size_t>(k)]});
      if (it == by_key.end() || it->second.empty()) {
        ++out.missing;
        continue;
      }
      out.events.push_back({it->second.front(), b.receive_utime[static_cast<std::size_t>(k)]});
      it->second.pop_front();
    }
  }
  for (const auto& [key, left] : by_key) out.unheard += static_cast<std::int64_t>(left.size());
  return out;
}

}  // namespace kfloc::estimator

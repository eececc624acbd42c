#pragma once
// The arrival order of an estimator's input messages, recorded for INPUTS_<NAME>
// (input_order_t): which channel, and the message's utime and seq, in the order the node
// handled them, and when it received each. kfloc-replay --follow-inputs feeds a log in this order, so that a replay
// reproduces a live run bit for bit although lcm-logger may have heard the senders
// interleaved differently. The batch is preallocated: recording allocates nothing.

#include <cstdint>
#include <string>
#include <vector>

#include "kfloc/common/clock.hpp"
#include "kfloc/input_order_t.hpp"

namespace kfloc::estimator {

class InputOrder {
 public:
  // Entries per batch; a full batch is sent at once. 48 entries of 26 bytes plus the channel
  // names keep a batch inside one Ethernet MTU (1,500 bytes): no IP fragments to lose.
  static constexpr int kCapacity = 48;

  InputOrder(const std::vector<std::string>& channels, const std::string& filter);

  void record(int channel, Utime utime, std::int64_t seq, Utime received);
  bool empty() const { return msg_.n == 0; }
  bool full() const { return msg_.n >= kCapacity; }
  // The batch so far, stamped `now`, for publishing; clear() starts the next one.
  input_order_t& batch(Utime now);
  void clear() { msg_.n = 0; }
  // Encoded bytes of a full batch: the publisher's buffer is sized for it once.
  std::size_t max_encoded_size() const { return max_encoded_size_; }

 private:
  input_order_t msg_;
  std::size_t max_encoded_size_ = 0;
};

}  // namespace kfloc::estimator

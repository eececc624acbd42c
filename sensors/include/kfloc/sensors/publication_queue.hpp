#pragma once
// Messages waiting for their publication time on the simulated clock: a measurement
// taken at utime is published at utime + latency, when the truth stream reaches it.
// Released in timestamp order; equal timestamps keep their push order (deterministic).

#include <cstdint>
#include <queue>
#include <vector>

#include "kfloc/common/clock.hpp"
#include "kfloc/sensors/messages.hpp"

namespace kfloc::sensors {

class PublicationQueue {
 public:
  void push(Utime timestamp, EncodedMessage message) {
    heap_.push(Entry{timestamp, order_++, std::move(message)});
  }

  // Calls f(timestamp, message) for every message with timestamp <= now.
  template <typename F>
  void release(Utime now, F&& f) {
    while (!heap_.empty() && heap_.top().timestamp <= now) {
      Entry e = heap_.top();
      heap_.pop();
      f(e.timestamp, e.message);
    }
  }

  std::size_t size() const { return heap_.size(); }
  void clear() { heap_ = {}; }

 private:
  struct Entry {
    Utime timestamp;
    std::uint64_t order;
    EncodedMessage message;
  };
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const {
      return a.timestamp != b.timestamp ? a.timestamp > b.timestamp : a.order > b.order;
    }
  };
  std::priority_queue<Entry, std::vector<Entry>, Later> heap_;
  std::uint64_t order_ = 0;
};

}  // namespace kfloc::sensors

#pragma once
// kfloc-replay's loops: estimator nodes fed from an lcm-log, what they publish written to
// another, stamped with the time of the input event that made it. Reading and writing go
// through LogReader and LogWriter (one buffer each), and the nodes allocate nothing per
// message, so replaying in log order allocates nothing per event.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kfloc/common/log_reader.hpp"
#include "kfloc/common/log_writer.hpp"
#include "kfloc/estimator/estimator_node.hpp"

namespace kfloc::estimator {

// The nodes' Publisher: each message becomes an event of the output log.
class LogPublisher final : public Publisher {
 public:
  explicit LogPublisher(LogWriter& out) : out_(out) {}
  // The timestamp of the events published from now on (the input event's, us).
  void set_timestamp(std::int64_t t) { timestamp_ = t; }
  void publish(const std::string& channel, const void* data, int size) override {
    out_.write(timestamp_, channel, data, size);
  }

 private:
  LogWriter& out_;
  std::int64_t timestamp_ = 0;
};

using Nodes = std::vector<std::unique_ptr<EstimatorNode>>;

// Every node sees the log's events in the order lcm-logger wrote them, each only those on
// its channels. With `copy_inputs` every input event goes to the output too, before what
// the nodes make of it.
class LogOrderReplay {
 public:
  LogOrderReplay(LogReader& in, LogPublisher& out, Nodes& nodes, bool copy_inputs);
  // Replays the next event; false at the end of the log. Throws LogError for a bad log
  // (the events before it are replayed) or an output that cannot be written.
  bool step();
  // The end of the log: the nodes' last status.
  void finish();
  std::int64_t events() const { return events_; }

 private:
  LogReader& in_;
  LogPublisher& out_;
  Nodes& nodes_;
  std::vector<std::vector<std::string>> channels_;  // per node
  bool copy_inputs_;
  std::int64_t events_ = 0;
};

// Each node sees its inputs in the order the live estimator of its name received them (its
// INPUTS_<NAME>, input_replay.hpp), one node after the other; the whole log is held in
// memory for that. Returns the number of events in the log. `stop` is polled between inputs.
// A damaged log (LogError) is replayed up to the damage, then the error is thrown.
std::int64_t replay_following_inputs(LogReader& in, LogPublisher& out, Nodes& nodes,
                                     bool copy_inputs, bool (*stop)());

// For sweeps that evaluate the estimates, not the live behaviour: each node sees its inputs
// sorted by their measurement time (stable: ties in log order), each arriving at that time,
// so no measurement is late and the engine never rewinds. Its final belief is the one the
// log-order replay reaches once every late measurement is fused; the estimates it publishes
// along the way hold all data up to their time, where the live ones (and the log-order
// replay's) lack what had not arrived yet. A message whose time is more than 10 s from its
// log time keeps its log time. The nodes' input events are held in memory (in one arena);
// returns the log's event count.
std::int64_t replay_in_measurement_order(LogReader& in, LogPublisher& out, Nodes& nodes,
                                         bool copy_inputs, bool (*stop)());

}  // namespace kfloc::estimator

#pragma once
// kfloc-replay --follow-inputs: a node's inputs from a log in the order the live estimator
// received them (its INPUTS_<NAME> batches), not in the order lcm-logger wrote them.

#include <cstdint>
#include <string>
#include <vector>

#include "kfloc/estimator/estimator_node.hpp"

namespace kfloc::estimator {

struct LoggedEvent {
  std::string channel;
  std::int64_t timestamp = 0;  // the logger's receive time, us
  std::vector<std::uint8_t> data;
};

struct FollowedInput {
  std::size_t event = 0;  // index into the log
  Utime arrival = 0;      // when the live estimator received it (its receive_utime)
};

struct FollowedInputs {
  std::vector<FollowedInput> events;  // in live arrival order
  std::int64_t batches = 0;         // INPUTS_<NAME> messages read
  std::int64_t recorded = 0;        // inputs they list
  std::int64_t missing = 0;         // listed but not in the log (the logger lost them)
  std::int64_t unheard = 0;         // input events in the log with no live record
  std::int64_t lost_batches = 0;    // gaps in the batches' seq: their inputs are unknown
  std::int64_t restarts = 0;        // the batches' seq went back: the live estimator restarted
  // Whether replaying these events can give the live estimates exactly.
  bool complete() const { return missing == 0 && lost_batches == 0 && restarts == 0; }
};

// Throws std::runtime_error when the log holds no INPUTS_<NAME> of the node or one that does
// not decode. A recorded input the log holds several copies of takes them in log order. The
// events carry the live arrival times, which the data clock's verdicts depend on.
FollowedInputs follow_inputs(const std::vector<LoggedEvent>& log, const EstimatorNode& node);

}  // namespace kfloc::estimator

#pragma once
// The estimator's message side, without a network: raw LCM messages in, encoded estimates,
// innovations and status out through a Publisher. The live process connects it to
// lcm::LCM; replay connects it to lcm-log files; the outputs depend only on the inputs.
//
// It joins four units, each with its own tests: decoding (message_decoder.hpp), counting
// (input_counters.hpp), publishing (output_publisher.hpp) and status (status_reporter.hpp);
// here is only the order in which they are called.

#include <memory>
#include <string>
#include <vector>

#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimator/input_counters.hpp"
#include "kfloc/estimator/input_order.hpp"
#include "kfloc/estimator/message_decoder.hpp"
#include "kfloc/estimator/output_publisher.hpp"
#include "kfloc/estimator/status_reporter.hpp"

namespace kfloc::estimator {

struct NodeOptions {
  std::string name = "ekf";      // instance name: channels EST_<NAME>, STATUS_<NAME>, INNOV_<NAME>
  double publish_rate = 10.0;    // Hz (simulated time) of predicted estimates; 0: off
  bool publish_after_update = true;
  double status_rate = 2.0;      // Hz (simulated time)
  bool publish_innovations = true;
  // INPUTS_<NAME>: the arrival order of the inputs, for kfloc-replay --follow-inputs.
  bool record_inputs = true;
  // Health stays INITIALIZING after (re)initialisation until the position uncertainty,
  // sqrt(trace) of the fused position covariance, is below this (m).
  double converged_position_sigma = 0.25;
};

// Reads the node's options from the scenario's `estimator.output` section (optional).
NodeOptions read_node_options(const Config& estimator_section, const std::string& name);

class EstimatorNode final : private RecordSink {
 public:
  EstimatorNode(std::unique_ptr<EstimatorCore> core, NodeOptions options, Publisher& publisher);

  // Channels to subscribe to.
  std::vector<std::string> channels() const;
  // Handles one received message. `arrival_wall` is the wall-clock arrival time (us): for
  // the data clock's future check and clock-jump confirmation (docs/estimator-inputs.md) and
  // the input record; the estimates depend on it only through those verdicts.
  void on_message(const std::string& channel, const void* data, int size, Utime arrival_wall);
  // Publishes the status if due (end of a log, shutdown): every measurement is fused on
  // arrival, so nothing else is pending.
  void flush();
  // No accepted input for `silent_s` wall seconds (the live process calls it from its wait
  // loop; replay never does): a status that says so, every sensor stale, so that a vehicle
  // whose sensors all stopped is seen at once and the launcher's heartbeat knows the process
  // is alive. The first input afterwards reports the recovery at once.
  void on_idle(double silent_s);

  using Counters = TotalCounts;
  const Counters& counters() const { return counters_.totals(); }
  const EstimatorCore& core() const { return *core_; }
  // Status message as it would be published now.
  estimator_status_t status() const { return status_.status(output_.next_status_seq()); }

  // What identifies a message of this node's inputs in a log: its channel (an index into
  // channels()) and its own utime and seq; false for a message the node would not take
  // (unknown channel, malformed). INPUTS_<NAME> records these in arrival order.
  struct InputKey {
    int channel = -1;
    Utime utime = 0;
    std::int64_t seq = 0;
  };
  bool input_key(const std::string& channel, const void* data, int size, InputKey& key) const;
  const std::string& inputs_channel() const { return output_.inputs_channel(); }

 private:
  void on_time(Utime t) override;
  void on_record(const UpdateRecord& record, const Estimate* after_update) override;
  bool handle(int sensor, const void* data, int size, Utime arrival);
  void push(const Measurement& m);
  void start_new_time_base();
  void publish_status_if_due();
  void send_inputs();

  std::unique_ptr<EstimatorCore> core_;
  NodeOptions options_;
  InputCounters counters_;
  OutputPublisher output_;
  StatusReporter status_;
  DecodedMessage decoded_;  // reused across messages
  InputOrder inputs_;
  std::vector<int> channel_of_sensor_;  // index into channels() per configured sensor
  Utime next_publish_ = -1;
  bool accepted_ = false;  // on_record ran for the measurement being pushed
  std::int64_t jumps_seen_ = 0;
};

}  // namespace kfloc::estimator

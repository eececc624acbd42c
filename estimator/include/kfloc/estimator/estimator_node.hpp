#pragma once
// The estimator's message side, without a network: raw LCM messages in (decoded and
// checked here), encoded estimates, innovations and status out through a Publisher.
// The live process connects it to lcm::LCM; replay connects it to lcm-log files; the
// outputs depend only on the inputs, so both give the same estimates.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimate_t.hpp"
#include "kfloc/estimator_status_t.hpp"
#include "kfloc/innovation_t.hpp"

namespace kfloc::estimator {

class Publisher {
 public:
  virtual ~Publisher() = default;
  virtual void publish(const std::string& channel, const void* data, int size) = 0;
};

struct NodeOptions {
  std::string name = "ekf";      // instance name: channels EST_<NAME>, STATUS_<NAME>, INNOV_<NAME>
  double publish_rate = 10.0;    // Hz (simulated time) of predicted estimates; 0: off
  bool publish_after_update = true;
  double status_rate = 2.0;      // Hz (simulated time)
  bool publish_innovations = true;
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
  // Handles one received message. `arrival_wall` is the wall-clock arrival time (us) for
  // latency statistics only: it never influences the estimates.
  void on_message(const std::string& channel, const void* data, int size, Utime arrival_wall);
  // Publishes the status if due (end of a log, shutdown): every measurement is fused on
  // arrival, so nothing else is pending.
  void flush();

  struct Counters {
    std::int64_t received = 0, malformed = 0, unknown_channel = 0, invalid = 0, late = 0,
                 future = 0, duplicate = 0, out_of_range = 0, fused = 0,
                 rejected = 0;
  };
  const Counters& counters() const { return counters_; }
  const EstimatorCore& core() const { return *core_; }
  // Status message as it would be published now.
  estimator_status_t status() const;

 private:
  struct SensorState {
    std::int64_t received = 0, fused = 0, rejected_gate = 0, invalid = 0, late = 0,
                 future = 0, duplicate = 0, out_of_range = 0;
    Utime last_utime = 0, last_fused = 0;  // of accepted measurements
    Utime last_heard = 0;  // the estimator's now when the last accepted one arrived
    bool seen = false;                     // a measurement was accepted
    bool reported_stale = true;            // staleness in the last published status
    UpdateRecord last;
  };

  void on_time(Utime t) override;
  void on_record(const UpdateRecord& record, const Estimate* after_update) override;
  bool decode_into(int sensor, const void* data, int size, Utime arrival);
  bool push(const Measurement& m);
  void count_invalid(SensorState& state);
  void count_out_of_range(SensorState& state);
  bool is_stale(std::size_t sensor, Utime now) const;
  void start_new_time_base();
  // Whether a sensor turned stale or recovered, the filter (re)initialised or the data
  // clock jumped since the last status: then a status goes out at once.
  bool status_changed() const;
  void publish_status_if_due();
  void publish_status();
  void publish_estimate(const Estimate& e, bool after_update);
  bool converged() const;

  std::unique_ptr<EstimatorCore> core_;
  NodeOptions options_;
  Publisher& publisher_;
  std::string est_channel_, status_channel_, innov_channel_;
  std::vector<SensorState> sensors_;
  Counters counters_;
  std::int64_t est_seq_ = 0, status_seq_ = 0;
  Utime next_publish_ = -1, next_status_ = -1;
  bool reported_initialized_ = false, reported_converged_ = false;
  bool accepted_ = false;  // on_record ran for the measurement being pushed
  double position_sigma_ = 0.0;  // of the last fused estimate, m
  std::int64_t reported_resets_ = 0, reported_jumps_ = 0, jumps_seen_ = 0;
  double latency_sum_ = 0.0, latency_max_ = 0.0;
  std::int64_t latency_count_ = 0;
  std::int64_t order_ = 0;
  // Reused messages: steady-state publishing does not allocate new buffers.
  estimate_t est_msg_;
  innovation_t innov_msg_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace kfloc::estimator

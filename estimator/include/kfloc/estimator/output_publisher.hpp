#pragma once
// The estimator's outputs as LCM messages: EST_<NAME> (estimate_t), INNOV_<NAME>
// (innovation_t), STATUS_<NAME> (estimator_status_t) and INPUTS_<NAME> (input_order_t), each
// with its own sequence number,
// encoded into reused messages and one buffer, so that steady-state publishing allocates
// nothing. Where they go is the Publisher's business (lcm::LCM live, an lcm-log in replay).

#include <cstdint>
#include <string>
#include <vector>

#include "kfloc/estimate_t.hpp"
#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimator_status_t.hpp"
#include "kfloc/innovation_t.hpp"
#include "kfloc/input_order_t.hpp"

namespace kfloc::estimator {

class Publisher {
 public:
  virtual ~Publisher() = default;
  virtual void publish(const std::string& channel, const void* data, int size) = 0;
};

class OutputPublisher {
 public:
  // `name` is the instance name: channels EST_<NAME>, INNOV_<NAME>, STATUS_<NAME>, INPUTS_<NAME>.
  OutputPublisher(Publisher& publisher, const EstimatorCore& core, const std::string& name);

  void estimate(const Estimate& e, bool after_update);
  void innovation(const UpdateRecord& record);
  // Sets msg.seq to the next status sequence number.
  void status(estimator_status_t& msg);
  std::int64_t next_status_seq() const { return status_seq_; }
  // Sets msg.seq to the next batch number.
  void inputs(input_order_t& msg);
  const std::string& inputs_channel() const { return inputs_channel_; }
  // Sizes the encoding buffer for messages up to `bytes` (once, at start).
  void reserve(std::size_t bytes) { buffer_.reserve(bytes); }

 private:
  template <typename T>
  void send(const std::string& channel, const T& msg);

  Publisher& publisher_;
  const EstimatorCore& core_;
  std::string est_channel_, status_channel_, innov_channel_, inputs_channel_;
  std::int64_t est_seq_ = 0, status_seq_ = 0, inputs_seq_ = 0;
  estimate_t est_msg_;
  innovation_t innov_msg_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace kfloc::estimator

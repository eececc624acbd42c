#pragma once
// The runtime of one simulated sensor process: subscribes SIM_TRUTH, feeds the truth to
// its SensorSampler and publishes each measurement (SENSOR_<NAME>) and its noise
// annotation (SIM_NOISE_<NAME>) when the truth stream reaches utime + latency.
// Malformed or non-finite truth is counted and dropped; a truth time far ahead of the
// stream is dropped and counted, and a jump that the stream confirms, or one back by more
// than a second (the simulator was restarted), resets the sensor (TruthTimeGuard).

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <string>

#include "kfloc/scenario/scenario.hpp"
#include "kfloc/sensors/publication_queue.hpp"
#include "kfloc/sensors/sensor_sampler.hpp"
#include "kfloc/sensors/truth_time_guard.hpp"

namespace kfloc::sensors {

struct DriverCounters {
  std::int64_t truth_received = 0;
  std::int64_t truth_malformed = 0;  // did not decode, or non-finite / negative time
  std::int64_t truth_time_rejected = 0;  // time far ahead of the stream, or out of range
  std::int64_t published = 0;        // measurements published
  std::int64_t publish_failed = 0;   // messages LCM could not send (lcm_publish != 0)
  std::int64_t resets = 0;
  std::int64_t scenario_seed_mismatch = 0;
};

class DriverNode {
 public:
  DriverNode(lcm::LCM& lcm, const scenario::Scenario& scenario, const std::string& sensor_name);

  const DriverCounters& counters() const { return counters_; }
  const SamplerCounters& sampler_counters() const { return sampler_->counters(); }
  Utime last_truth_utime() const { return last_truth_; }
  const std::string& sensor_name() const { return sensor_; }

 private:
  void on_truth(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void on_scenario(const lcm::ReceiveBuffer* rbuf, const std::string& channel);

  lcm::LCM& lcm_;
  const scenario::Scenario& scenario_;
  std::string sensor_;
  std::unique_ptr<SensorSampler> sampler_;
  PublicationQueue queue_;
  std::vector<Measurement> measurements_;
  Utime last_truth_ = -1;
  TruthTimeGuard time_guard_;
  DriverCounters counters_;
};

}  // namespace kfloc::sensors

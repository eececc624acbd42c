#include "kfloc/sensors/driver_node.hpp"

#include <spdlog/spdlog.h>

#include "kfloc/common/lcm_io.hpp"
#include "kfloc/sensors/messages.hpp"

namespace kfloc::sensors {

DriverNode::DriverNode(lcm::LCM& lcm, const scenario::Scenario& scenario, const std::string& sensor_name)
    : lcm_(lcm),
      scenario_(scenario),
      sensor_(sensor_name),
      sampler_(std::make_unique<SensorSampler>(scenario, sensor_name)) {
  with_queue_capacity(lcm_.subscribe(scenario::kTruthChannel, &DriverNode::on_truth, this));
  with_queue_capacity(lcm_.subscribe(scenario::kScenarioChannel, &DriverNode::on_scenario, this));
}

void DriverNode::on_truth(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  ++counters_.truth_received;
  truth_t msg;
  scenario::TruthState truth;
  if (!decode(*rbuf, msg) || !from_message(msg, truth)) {
    ++counters_.truth_malformed;
    return;
  }
  switch (time_guard_.judge(truth.utime)) {
    case TruthTimeGuard::Verdict::Reject:
      ++counters_.truth_time_rejected;
      return;
    case TruthTimeGuard::Verdict::Restart:
      spdlog::warn("truth time jumped from {:.2f} s to {:.2f} s: simulator restarted, "
                   "resetting the sensor", to_seconds(last_truth_), to_seconds(truth.utime));
      sampler_ = std::make_unique<SensorSampler>(scenario_, sensor_);
      queue_.clear();
      ++counters_.resets;
      last_truth_ = -1;
      break;
    case TruthTimeGuard::Verdict::Accept:
      break;
  }
  if (truth.utime > last_truth_) last_truth_ = truth.utime;
  measurements_.clear();
  sampler_->push_truth(truth, measurements_);
  for (const auto& m : measurements_) {
    if (m.outcome == SampleOutcome::Measured) queue_.push(m.publish_utime, encode_measurement(m));
    queue_.push(m.publish_utime, encode_noise(m));
  }
  queue_.release(last_truth_, [&](Utime, const EncodedMessage& e) {
    if (lcm_.publish(e.channel, e.bytes.data(), static_cast<unsigned>(e.bytes.size())) != 0) {
      // The kernel refused the datagram (ENOBUFS, EAGAIN): lost at the source, and said so.
      if (counters_.publish_failed++ == 0) {
        spdlog::warn("publishing on {} failed: the message is lost (the periodic line "
                     "counts publish failures)", e.channel);
      }
      return;
    }
    if (e.channel.rfind("SENSOR_", 0) == 0) ++counters_.published;
  });
}

void DriverNode::on_scenario(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
  scenario_t msg;
  if (!decode(*rbuf, msg)) return;
  if (static_cast<std::uint64_t>(msg.seed) != scenario_.seed) {
    if (counters_.scenario_seed_mismatch++ == 0) {
      spdlog::warn("the simulator runs seed {} but this driver seed {}: pass the same --seed "
                   "to every process", msg.seed, scenario_.seed);
    }
  }
}

}  // namespace kfloc::sensors

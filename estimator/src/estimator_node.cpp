#include "kfloc/estimator/estimator_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "kfloc/common/clock.hpp"

namespace kfloc::estimator {
namespace {
// Largest LRF scan decoded without growing the reused buffer.
constexpr std::size_t kReservedParts = 256;
}  // namespace

NodeOptions read_node_options(const Config& estimator_section, const std::string& name) {
  NodeOptions o;
  o.name = name;
  if (const auto out = estimator_section.optional_child("output")) {
    o.publish_rate = out->get_nonnegative("publish_rate", o.publish_rate);
    if (o.publish_rate > 1000.0) out->fail("publish_rate", "must be <= 1000 Hz (0: off)");
    o.publish_after_update = out->get<bool>("publish_after_update", o.publish_after_update);
    o.status_rate = out->get_nonnegative("status_rate", o.status_rate);
    if (o.status_rate > 100.0) out->fail("status_rate", "must be <= 100 Hz (0: off)");
    o.publish_innovations = out->get<bool>("publish_innovations", o.publish_innovations);
    o.record_inputs = out->get<bool>("record_inputs", o.record_inputs);
    o.converged_position_sigma =
        out->get_positive("converged_position_sigma", o.converged_position_sigma);
  }
  return o;
}

EstimatorNode::EstimatorNode(std::unique_ptr<EstimatorCore> core, NodeOptions options,
                             Publisher& publisher)
    : core_(std::move(core)),
      options_(std::move(options)),
      counters_(core_->sensors().size()),
      output_(publisher, *core_, options_.name),
      status_(*core_, counters_,
              StatusOptions{options_.name, options_.status_rate, options_.converged_position_sigma}),
      inputs_(channels(), options_.name) {
  decoded_.parts.reserve(kReservedParts);
  output_.reserve(inputs_.max_encoded_size());
  const auto inputs = channels();
  for (const auto& s : core_->sensors()) {
    channel_of_sensor_.push_back(static_cast<int>(
        std::find(inputs.begin(), inputs.end(), s.channel) - inputs.begin()));
  }
}

std::vector<std::string> EstimatorNode::channels() const {
  std::vector<std::string> out;
  for (const auto& s : core_->sensors()) {
    if (std::find(out.begin(), out.end(), s.channel) == out.end()) out.push_back(s.channel);
  }
  return out;
}

void EstimatorNode::on_message(const std::string& channel, const void* data, int size,
                               Utime arrival_wall) {
  const Utime started = monotonic_utime();
  counters_.message();
  bool matched = false, handled = false;
  const auto& specs = core_->sensors();
  for (std::size_t i = 0; i < specs.size() && !handled; ++i) {
    if (specs[i].channel != channel) continue;
    matched = true;
    handled = handle(static_cast<int>(i), data, size, arrival_wall);
  }
  if (!matched) counters_.unknown_channel();
  if (matched && !handled) counters_.unknown_beacon();  // every sensor of it said: not mine
  publish_status_if_due();
  status_.processing_latency(to_seconds(monotonic_utime() - started));
}

// Decodes a message for `sensor`; false if it is not that sensor's (a range channel shared
// by beacons carries other ids), true once handled (pushed or counted as dropped).
bool EstimatorNode::handle(int sensor, const void* data, int size, Utime arrival) {
  const SensorSpec& spec = core_->sensors()[static_cast<std::size_t>(sensor)];
  decode_message(spec, sensor, data, size, arrival, decoded_);
  switch (decoded_.outcome) {
    case Decoded::OtherSensor:
      return false;
    case Decoded::Malformed:
      counters_.malformed(sensor);
      spdlog::debug("malformed message for sensor {} dropped", spec.name);
      return true;
    case Decoded::NoFix:
    case Decoded::Ok:
      break;
  }
  if (options_.record_inputs) {
    inputs_.record(channel_of_sensor_[static_cast<std::size_t>(sensor)], decoded_.utime,
                   decoded_.seq, arrival);
    if (inputs_.full()) send_inputs();
  }
  counters_.received(sensor);
  if (decoded_.outcome == Decoded::NoFix) {
    counters_.invalid(sensor);
    return true;
  }
  for (const Measurement& m : decoded_.parts) {
    if (!m.finite()) {
      counters_.invalid(sensor);
    } else if (!decoded_.plausible || !within_limits(spec, m)) {
      counters_.out_of_range(sensor);
    } else {
      push(m);
    }
  }
  return true;
}

// Hands a measurement to the engine (which fuses it at once) and counts why it was dropped,
// if it was. Freshness only follows accepted measurements, so a rejected one cannot fake it.
void EstimatorNode::push(const Measurement& m) {
  accepted_ = false;
  const FuseResult result = core_->push(m, *this);
  if (accepted_) {  // the engine took it (on_record ran): whatever the fuser made of it
    status_.accepted(m);
  } else {
    counters_.dropped(m.sensor, result);
  }
}

// Predicted estimates at fixed ticks of the data clock, each published when the first
// measurement at or after its tick arrives, from the filter as it was just before that
// measurement: so they follow measurement time (replay matches live) and never run ahead
// of the fused estimates. Catching up is bounded: after a gap the ticks resume from now.
void EstimatorNode::on_time(Utime t) {
  // After a confirmed clock jump the engine starts empty, so the measurement that made it
  // is fused in order and this is the first call on the new time base.
  if (core_->clock_jumps() != jumps_seen_) start_new_time_base();
  const Utime period = period_of(options_.publish_rate);
  if (period <= 0) return;
  constexpr Utime kMaxCatchUpTicks = 10;
  if (next_publish_ < 0) {
    next_publish_ = (t / period + 1) * period;
  } else if (t - next_publish_ > kMaxCatchUpTicks * period) {
    next_publish_ = (t / period) * period;
  }
  while (next_publish_ <= t) {
    Estimate e;
    if (core_->estimate_at(next_publish_, e)) output_.estimate(e, false);
    next_publish_ += period;
  }
}

void EstimatorNode::on_record(const UpdateRecord& record, const Estimate* after_update) {
  accepted_ = true;
  counters_.processed(record);
  status_.processed(record, after_update);
  if (!record.is_update()) return;
  // The estimate that includes the measurement goes out first: it is what a controller waits for.
  if (after_update != nullptr && options_.publish_after_update) {
    output_.estimate(*after_update, true);
  }
  if (options_.publish_innovations) output_.innovation(record);
}

void EstimatorNode::start_new_time_base() {
  jumps_seen_ = core_->clock_jumps();
  status_.new_time_base();
  next_publish_ = -1;
  spdlog::warn("{}: the data clock jumped (confirmed by several sensors): filter restarted",
               options_.name);
}

void EstimatorNode::publish_status_if_due() {
  if (!status_.due()) return;
  estimator_status_t msg = status_.status(output_.next_status_seq());
  output_.status(msg);
  status_.reported();
  send_inputs();
}

void EstimatorNode::send_inputs() {
  if (inputs_.empty()) return;
  output_.inputs(inputs_.batch(std::max<Utime>(0, core_->newest())));
  inputs_.clear();
}

void EstimatorNode::on_idle(double silent_s) {
  estimator_status_t msg = status_.idle_status(output_.next_status_seq(), silent_s);
  output_.status(msg);
  status_.reported_idle();
  send_inputs();
}

void EstimatorNode::flush() {
  publish_status_if_due();
  send_inputs();
}

bool EstimatorNode::input_key(const std::string& channel, const void* data, int size,
                              InputKey& key) const {
  const auto& specs = core_->sensors();
  DecodedMessage decoded;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].channel != channel) continue;
    decode_message(specs[i], static_cast<int>(i), data, size, 0, decoded);
    if (decoded.outcome == Decoded::Ok || decoded.outcome == Decoded::NoFix) {
      key = {channel_of_sensor_[i], decoded.utime, decoded.seq};
      return true;
    }
    if (decoded.outcome == Decoded::Malformed) return false;
  }
  return false;
}

}  // namespace kfloc::estimator

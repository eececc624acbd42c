#include "kfloc/estimator/status_reporter.hpp"

#include "kfloc/common/clock.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace kfloc::estimator {
StatusReporter::StatusReporter(const EstimatorCore& core, const InputCounters& counters,
                               StatusOptions options)
    : core_(core), counters_(counters), options_(std::move(options)),
      sensors_(core.sensors().size()) {}

void StatusReporter::accepted(const Measurement& m) {
  Freshness& s = sensors_[static_cast<std::size_t>(m.sensor)];
  s.seen = true;
  s.last_heard = core_.newest();
  if (listening_since_ < 0 && valid_utime(s.last_heard)) listening_since_ = s.last_heard;
}

void StatusReporter::processed(const UpdateRecord& record, const Estimate* after_update) {
  if (record.result == FuseResult::Initialising) position_sigma_ = 0.0;  // not known yet
  if (!record.is_update()) return;
  if (after_update != nullptr) {
    position_sigma_ = std::sqrt(std::max(0.0, after_update->position_covariance.trace()));
  }
  Freshness& s = sensors_[static_cast<std::size_t>(record.sensor)];
  s.last = record;
  if (record.result == FuseResult::Fused) s.last_fused = record.utime;
}

void StatusReporter::new_time_base() {
  for (auto& s : sensors_) {
    s.seen = false;
    s.last_heard = 0;
  }
  next_status_ = -1;
  listening_since_ = -1;
  position_sigma_ = 0.0;
}

void StatusReporter::processing_latency(double seconds) {
  latency_sum_ += seconds;
  latency_max_ = std::max(latency_max_, seconds);
  ++latency_count_;
}

// Judged by when the sensor was last heard from on the estimator's clock, not by its
// measurement time, so that a sensor's latency does not count as silence. A sensor not heard
// yet is silent since the estimator began to listen: a 1 Hz USBL is not stale in the first
// second of a run, only once its timeout has passed without it. Both times come from the
// DataClock; the difference saturates all the same, so that a caller that reports a
// measurement before the engine took it (its clock still unset) cannot overflow it.
bool StatusReporter::is_stale(std::size_t sensor, Utime now) const {
  const Freshness& s = sensors_[sensor];
  if (!s.seen && listening_since_ < 0) return true;  // nothing accepted yet
  const Utime silent_since = s.seen ? s.last_heard : listening_since_;
  return saturating_sub(now, silent_since) > to_utime(core_.sensors()[sensor].stale_timeout);
}

// Initialised, and no fused estimate since (re)initialisation has left the position more
// uncertain than the threshold.
bool StatusReporter::converged() const {
  return core_.initialized() && position_sigma_ > 0.0 &&
         position_sigma_ <= options_.converged_position_sigma;
}

bool StatusReporter::changed() const {
  if (core_.initialized() != reported_initialized_ || converged() != reported_converged_ ||
      core_.resets() != reported_resets_ || core_.clock_jumps() != reported_jumps_ ||
      core_.track_state() != reported_track_ ||
      core_.relocalisations() != reported_relocalisations_) {
    return true;
  }
  const Utime now = core_.newest();
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    if (is_stale(i, now) != sensors_[i].reported_stale) return true;
  }
  return false;
}

bool StatusReporter::due() {
  const Utime now = core_.newest();
  if (!valid_utime(now)) return false;  // nothing accepted yet
  const Utime status_period = period_of(options_.status_rate);
  bool due = changed();
  if (status_period > 0) {
    if (next_status_ < 0) next_status_ = (now / status_period + 1) * status_period;
    if (now >= next_status_) {
      due = true;
      next_status_ = (now / status_period + 1) * status_period;
    }
  }
  return due;
}

void StatusReporter::reported() {
  const Utime now = core_.newest();
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    sensors_[i].reported_stale = is_stale(i, now);
  }
  reported_initialized_ = core_.initialized();
  reported_converged_ = converged();
  reported_resets_ = core_.resets();
  reported_jumps_ = core_.clock_jumps();
  reported_track_ = core_.track_state();
  reported_relocalisations_ = core_.relocalisations();
}

estimator_status_t StatusReporter::idle_status(std::int64_t seq, double silent_s) const {
  estimator_status_t msg = status(seq);
  for (auto& a : msg.sensors) a.stale = true;
  if (core_.initialized()) {
    msg.health = estimator_status_t::HEALTH_DEGRADED;
    msg.message = fmt::format("no accepted input for {:.1f} s", silent_s);
  } else {
    msg.message =
        fmt::format("waiting for data to initialise: no accepted input for {:.1f} s", silent_s);
  }
  return msg;
}

void StatusReporter::reported_idle() {
  reported();
  for (auto& s : sensors_) s.reported_stale = true;
}

estimator_status_t StatusReporter::status(std::int64_t seq) const {
  estimator_status_t msg;
  const Utime now = core_.newest();
  msg.utime = std::max<Utime>(0, core_.fused_until());
  msg.seq = seq;
  msg.filter = options_.name;
  msg.algorithm = core_.algorithm();
  msg.filter_resets = core_.resets();
  msg.clock_jumps = core_.clock_jumps();
  msg.processing_latency_mean = latency_count_ ? latency_sum_ / latency_count_ : 0.0;
  msg.processing_latency_max = latency_max_;
  msg.num_sensors = static_cast<int32_t>(sensors_.size());
  std::string stale_names;
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    const SensorSpec& spec = core_.sensors()[i];
    const Freshness& s = sensors_[i];
    const SensorCounts& c = counters_.sensor(i);
    aiding_status_t a;
    a.sensor = spec.name;
    a.nz = s.last.nz;
    for (int k = 0; k < s.last.nz; ++k) {
      a.innovation.push_back(s.last.innovation[k]);
      a.innovation_variance.push_back(s.last.innovation_covariance(k, k));
    }
    a.test_ratio = s.last.gate > 0 ? s.last.nis / s.last.gate : 0.0;
    a.fused = s.last.result == FuseResult::Fused;
    a.received = c.received;
    a.fused_count = c.fused;
    a.rejected_gate = c.rejected_gate;
    a.rejected_invalid = c.invalid;
    a.rejected_late = c.late;
    a.rejected_future = c.future;
    a.rejected_duplicate = c.duplicate;
    a.rejected_out_of_range = c.out_of_range;
    a.rejected_unknown_id = c.unknown_id;
    a.rejected_numeric = c.numeric;
    a.last_fused_utime = s.last_fused;
    a.stale = !valid_utime(now) || is_stale(i, now);
    if (a.stale) stale_names += (stale_names.empty() ? "" : ", ") + spec.name;
    msg.sensors.push_back(a);
  }
  const TrackState track = core_.track_state();
  if (track == TrackState::Lost) {
    msg.health = estimator_status_t::HEALTH_LOST;
    msg.message = core_.initialized()
                      ? fmt::format("lost: relocalising from the scans ({} relocalisations so far)",
                                    core_.relocalisations())
                      : std::string("lost: no initial pose, localising from the scans");
  } else if (track == TrackState::Relocalising) {
    msg.health = estimator_status_t::HEALTH_RELOCALISING;
    msg.message = fmt::format("relocalised (relocalisation {}): confirming with the next scans",
                              core_.relocalisations());
  } else if (!core_.initialized()) {
    msg.health = estimator_status_t::HEALTH_INITIALIZING;
    msg.message = "waiting for data to initialise";
  } else if (!converged()) {
    msg.health = estimator_status_t::HEALTH_INITIALIZING;
    msg.message = position_sigma_ > 0.0
                      ? fmt::format("converging: position sigma {:.3f} m", position_sigma_)
                      : std::string("converging: no update fused since initialisation");
  } else if (!stale_names.empty()) {
    msg.health = estimator_status_t::HEALTH_DEGRADED;
    msg.message = "stale: " + stale_names;
  } else {
    msg.health = estimator_status_t::HEALTH_OK;
    msg.message = "ok";
  }
  return msg;
}

}  // namespace kfloc::estimator

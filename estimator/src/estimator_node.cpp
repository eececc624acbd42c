#include "kfloc/estimator/estimator_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "kfloc/ahrs_t.hpp"
#include "kfloc/common/clock.hpp"
#include "kfloc/depth_t.hpp"
#include "kfloc/dvl_t.hpp"
#include "kfloc/lrf_scan_t.hpp"
#include "kfloc/range_t.hpp"
#include "kfloc/wheel_odometry_t.hpp"

namespace kfloc::estimator {
namespace {

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

template <typename T>
bool decode_exact(const void* data, int size, T& msg) {
  return msg.decode(data, 0, size) == size;
}

Utime period_us(double rate_hz) { return rate_hz > 0 ? to_utime(1.0 / rate_hz) : 0; }

// Longest odometry interval a message may claim, s.
constexpr double kMaxOdometryInterval = 10.0;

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
    o.converged_position_sigma =
        out->get_positive("converged_position_sigma", o.converged_position_sigma);
  }
  return o;
}

EstimatorNode::EstimatorNode(std::unique_ptr<EstimatorCore> core, NodeOptions options,
                             Publisher& publisher)
    : core_(std::move(core)), options_(std::move(options)), publisher_(publisher) {
  const std::string suffix = upper(options_.name);
  est_channel_ = "EST_" + suffix;
  status_channel_ = "STATUS_" + suffix;
  innov_channel_ = "INNOV_" + suffix;
  sensors_.resize(core_->sensors().size());
  est_msg_.filter = options_.name;
  est_msg_.algorithm = core_->algorithm();
  est_msg_.model = core_->model();
  est_msg_.frame = core_->frame();
  est_msg_.state_names = core_->state_names();
  est_msg_.n = static_cast<int32_t>(est_msg_.state_names.size());
  est_msg_.state.assign(static_cast<std::size_t>(est_msg_.n), 0.0);
  est_msg_.covariance.assign(static_cast<std::size_t>(est_msg_.n),
                             std::vector<double>(static_cast<std::size_t>(est_msg_.n), 0.0));
  innov_msg_.filter = options_.name;
  // Sized once for the largest measurement: LCM encodes the first nz of each, so filling
  // a message never resizes (nor allocates) a vector.
  constexpr auto kMax = static_cast<std::size_t>(Measurement::kMaxDim);
  innov_msg_.innovation.assign(kMax, 0.0);
  innov_msg_.measurement.assign(kMax, 0.0);
  innov_msg_.innovation_covariance.assign(kMax, std::vector<double>(kMax, 0.0));
  buffer_.reserve(4096);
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
  ++counters_.received;
  bool matched = false;
  const auto& specs = core_->sensors();
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].channel != channel) continue;
    matched = true;
    if (decode_into(static_cast<int>(i), data, size, arrival_wall)) break;
  }
  if (!matched) ++counters_.unknown_channel;
  publish_status_if_due();
  const double latency = to_seconds(monotonic_utime() - started);
  latency_sum_ += latency;
  latency_max_ = std::max(latency_max_, latency);
  ++latency_count_;
}

void EstimatorNode::count_invalid(SensorState& state) {
  ++state.invalid;
  ++counters_.invalid;
}

// Invalid with a reason of its own: finite, but outside the sensor's physical limits.
void EstimatorNode::count_out_of_range(SensorState& state) {
  count_invalid(state);
  ++state.out_of_range;
  ++counters_.out_of_range;
}

// Decodes a message for sensor `index`; false if it is not that sensor's (a range channel
// shared by beacons carries other ids), true once handled (pushed or counted as dropped).
bool EstimatorNode::decode_into(int index, const void* data, int size, Utime arrival) {
  const SensorSpec& spec = core_->sensors()[static_cast<std::size_t>(index)];
  SensorState& state = sensors_[static_cast<std::size_t>(index)];
  Measurement m;
  m.sensor = index;
  m.kind = spec.kind;
  m.arrival = arrival;
  m.dim = dimension(spec.kind);
  bool ok = false;
  bool plausible = true;  // kind-specific checks beyond the per-component limits
  switch (spec.kind) {
    case SensorKind::Attitude: {
      ahrs_t msg{};
      if ((ok = decode_exact(data, size, msg))) {
        m.utime = msg.utime;
        m.seq = msg.seq;
        for (int k = 0; k < 3; ++k) {
          m.z[static_cast<std::size_t>(k)] = msg.attitude[k];
          m.z[static_cast<std::size_t>(k + 3)] = msg.angular_rate[k];
        }
      }
      break;
    }
    case SensorKind::Velocity: {
      dvl_t msg{};
      if ((ok = decode_exact(data, size, msg))) {
        m.utime = msg.utime;
        m.seq = msg.seq;
        for (int k = 0; k < 3; ++k) m.z[static_cast<std::size_t>(k)] = msg.velocity[k];
        if (!msg.bottom_lock) {  // no valid velocity without bottom lock
          ++state.received;
          count_invalid(state);
          return true;
        }
      }
      break;
    }
    case SensorKind::Depth: {
      depth_t msg{};
      if ((ok = decode_exact(data, size, msg))) {
        m.utime = msg.utime;
        m.seq = msg.seq;
        m.z[0] = msg.depth;
      }
      break;
    }
    case SensorKind::Range: {
      range_t msg{};
      if ((ok = decode_exact(data, size, msg))) {
        if (msg.beacon_id != spec.id) return false;
        m.utime = msg.utime;
        m.seq = msg.seq;
        m.id = msg.beacon_id;
        m.z[0] = msg.range;
      }
      break;
    }
    case SensorKind::Odometry: {
      wheel_odometry_t msg{};
      if ((ok = decode_exact(data, size, msg))) {
        m.utime = msg.utime;
        m.seq = msg.seq;
        m.z = {msg.velocity, msg.yaw_rate, msg.delta_left, msg.delta_right, 0.0, 0.0};
        m.aux = msg.dt;
        plausible = msg.dt >= 0.0 && msg.dt <= kMaxOdometryInterval;
      }
      break;
    }
    case SensorKind::Landmark: {
      lrf_scan_t msg{};
      if ((ok = decode_exact(data, size, msg))) {
        ++state.received;
        m.utime = msg.utime;
        m.seq = msg.seq;
        int part = 0;
        for (const auto& obs : msg.observations) {
          Measurement o = m;
          o.id = obs.landmark_id;
          o.part = part++;
          o.z[0] = obs.range;
          o.z[1] = obs.bearing;
          if (!o.finite()) {
            count_invalid(state);
            continue;
          }
          if (!within_limits(spec, o)) {
            count_out_of_range(state);
            continue;
          }
          push(o);
        }
        return true;
      }
      break;
    }
  }
  if (!ok) {
    ++counters_.malformed;
    ++state.invalid;
    spdlog::debug("malformed message for sensor {} dropped", spec.name);
    return true;
  }
  ++state.received;
  // Non-finite values are the engine's to count; finite ones outside the physical limits
  // are invalid with a reason of their own.
  if (m.finite() && (!plausible || !within_limits(spec, m))) {
    count_out_of_range(state);
    return true;
  }
  push(m);
  return true;
}

// Hands a measurement to the engine (which fuses it at once) and counts why it was
// dropped, if it was. The sensor's last time only follows accepted measurements, so a
// rejected one cannot fake freshness.
bool EstimatorNode::push(const Measurement& m) {
  SensorState& state = sensors_[static_cast<std::size_t>(m.sensor)];
  accepted_ = false;
  const FuseResult result = core_->push(m, *this);
  if (accepted_) {  // the engine took it (on_record ran): whatever the fuser made of it
    state.seen = true;
    state.last_utime = std::max(state.last_utime, m.utime);
    state.last_heard = core_->newest();
    return true;
  }
  switch (result) {
    case FuseResult::Late:
      ++state.late;
      ++counters_.late;
      break;
    case FuseResult::Future:
      ++state.future;
      ++counters_.future;
      break;
    case FuseResult::Duplicate:
      ++state.duplicate;
      ++counters_.duplicate;
      break;
    default:  // refused at the door: non-finite, or a time out of range
      count_invalid(state);
  }
  return false;
}

// Predicted estimates at fixed ticks of the data clock, each published when the first
// measurement at or after its tick arrives, from the filter as it was just before that
// measurement: so they follow measurement time (replay matches live) and never run ahead
// of the fused estimates. Catching up is bounded: after a gap the ticks resume from now.
void EstimatorNode::on_time(Utime t) {
  // After a confirmed clock jump the engine starts empty, so the measurement that made it
  // is fused in order and this is the first call on the new time base.
  if (core_->clock_jumps() != jumps_seen_) start_new_time_base();
  const Utime period = period_us(options_.publish_rate);
  if (period <= 0) return;
  constexpr Utime kMaxCatchUpTicks = 10;
  if (next_publish_ < 0) {
    next_publish_ = (t / period + 1) * period;
  } else if (t - next_publish_ > kMaxCatchUpTicks * period) {
    next_publish_ = (t / period) * period;
  }
  while (next_publish_ <= t) {
    Estimate e;
    if (core_->estimate_at(next_publish_, e)) publish_estimate(e, false);
    next_publish_ += period;
  }
}

void EstimatorNode::on_record(const UpdateRecord& record, const Estimate* after_update) {
  SensorState& state = sensors_[static_cast<std::size_t>(record.sensor)];
  accepted_ = true;
  if (record.result == FuseResult::RejectedInvalid) {
    ++state.invalid;
    ++counters_.invalid;
  }
  if (record.result == FuseResult::Initialising) position_sigma_ = 0.0;  // not known yet
  if (!record.is_update()) return;
  if (after_update != nullptr) {
    position_sigma_ = std::sqrt(std::max(0.0, after_update->position_covariance.trace()));
  }
  state.last = record;
  if (record.result == FuseResult::Fused) {
    ++state.fused;
    ++counters_.fused;
    state.last_fused = record.utime;
  } else {
    ++state.rejected_gate;
    ++counters_.rejected;
  }
  // The estimate that includes the measurement goes out first: it is what a controller waits for.
  if (after_update != nullptr && options_.publish_after_update) {
    publish_estimate(*after_update, true);
  }
  if (options_.publish_innovations) {
    innov_msg_.utime = record.utime;
    innov_msg_.sensor = core_->sensors()[static_cast<std::size_t>(record.sensor)].name;
    innov_msg_.nz = record.nz;
    for (int i = 0; i < record.nz; ++i) {
      innov_msg_.innovation[static_cast<std::size_t>(i)] = record.innovation[i];
      innov_msg_.measurement[static_cast<std::size_t>(i)] = record.measurement[i];
      auto& row = innov_msg_.innovation_covariance[static_cast<std::size_t>(i)];
      for (int j = 0; j < record.nz; ++j)
        row[static_cast<std::size_t>(j)] = record.innovation_covariance(i, j);
    }
    innov_msg_.nis = record.nis;
    innov_msg_.gate = record.gate;
    innov_msg_.fused = record.result == FuseResult::Fused;
    buffer_.resize(static_cast<std::size_t>(innov_msg_.getEncodedSize()));
    innov_msg_.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
    publisher_.publish(innov_channel_, buffer_.data(), static_cast<int>(buffer_.size()));
  }
}

void EstimatorNode::publish_estimate(const Estimate& e, bool after_update) {
  est_msg_.utime = e.utime;
  est_msg_.seq = est_seq_++;
  est_msg_.after_update = after_update;
  for (int i = 0; i < 3; ++i) {
    est_msg_.position[i] = e.position[i];
    est_msg_.attitude[i] = e.attitude[i];
    for (int j = 0; j < 3; ++j) {
      est_msg_.position_covariance[i][j] = e.position_covariance(i, j);
      est_msg_.attitude_covariance[i][j] = e.attitude_covariance(i, j);
    }
  }
  for (int i = 0; i < est_msg_.n; ++i) {
    est_msg_.state[static_cast<std::size_t>(i)] = e.x[i];
    for (int j = 0; j < est_msg_.n; ++j)
      est_msg_.covariance[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = e.P(i, j);
  }
  buffer_.resize(static_cast<std::size_t>(est_msg_.getEncodedSize()));
  est_msg_.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
  publisher_.publish(est_channel_, buffer_.data(), static_cast<int>(buffer_.size()));
}

// After a jump of the data clock nothing measured on the old time base says anything about
// freshness, and the publication ticks start again from the new one.
void EstimatorNode::start_new_time_base() {
  jumps_seen_ = core_->clock_jumps();
  for (auto& s : sensors_) {
    s.seen = false;
    s.last_utime = 0;
    s.last_heard = 0;
  }
  next_publish_ = -1;
  next_status_ = -1;
  position_sigma_ = 0.0;
  spdlog::warn("{}: the data clock jumped (confirmed by several sensors): filter restarted",
               options_.name);
}

// Judged by when the sensor was last heard from on the estimator's clock, not by its
// measurement time, so that a sensor's latency does not count as silence. Both times are
// valid (DataClock), so the difference cannot overflow.
bool EstimatorNode::is_stale(std::size_t sensor, Utime now) const {
  const SensorState& s = sensors_[sensor];
  return !s.seen || now - s.last_heard > to_utime(core_->sensors()[sensor].stale_timeout);
}

// Initialised, and no fused estimate since (re)initialisation has left the position more
// uncertain than the threshold.
bool EstimatorNode::converged() const {
  return core_->initialized() && position_sigma_ > 0.0 &&
         position_sigma_ <= options_.converged_position_sigma;
}

bool EstimatorNode::status_changed() const {
  if (core_->initialized() != reported_initialized_ || converged() != reported_converged_ ||
      core_->resets() != reported_resets_ || core_->clock_jumps() != reported_jumps_) {
    return true;
  }
  const Utime now = core_->newest();
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    if (is_stale(i, now) != sensors_[i].reported_stale) return true;
  }
  return false;
}

// Status at its own ticks of the data clock, and at once when something changed.
void EstimatorNode::publish_status_if_due() {
  const Utime now = core_->newest();
  if (!valid_utime(now)) return;  // nothing accepted yet
  const Utime status_period = period_us(options_.status_rate);
  bool due = status_changed();
  if (status_period > 0) {
    if (next_status_ < 0) next_status_ = (now / status_period + 1) * status_period;
    if (now >= next_status_) {
      due = true;
      next_status_ = (now / status_period + 1) * status_period;
    }
  }
  if (due) publish_status();
}

void EstimatorNode::publish_status() {
  estimator_status_t msg = status();
  msg.seq = status_seq_++;
  buffer_.resize(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
  publisher_.publish(status_channel_, buffer_.data(), static_cast<int>(buffer_.size()));
  const Utime now = core_->newest();
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    sensors_[i].reported_stale = is_stale(i, now);
  }
  reported_initialized_ = core_->initialized();
  reported_converged_ = converged();
  reported_resets_ = core_->resets();
  reported_jumps_ = core_->clock_jumps();
}

estimator_status_t EstimatorNode::status() const {
  estimator_status_t msg;
  const Utime now = core_->newest();
  msg.utime = std::max<Utime>(0, core_->fused_until());
  msg.seq = status_seq_;
  msg.filter = options_.name;
  msg.algorithm = core_->algorithm();
  msg.filter_resets = core_->resets();
  msg.clock_jumps = core_->clock_jumps();
  msg.processing_latency_mean = latency_count_ ? latency_sum_ / latency_count_ : 0.0;
  msg.processing_latency_max = latency_max_;
  msg.num_sensors = static_cast<int32_t>(sensors_.size());
  std::string stale_names;
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    const SensorSpec& spec = core_->sensors()[i];
    const SensorState& s = sensors_[i];
    aiding_status_t a;
    a.sensor = spec.name;
    a.nz = s.last.nz;
    for (int k = 0; k < s.last.nz; ++k) {
      a.innovation.push_back(s.last.innovation[k]);
      a.innovation_variance.push_back(s.last.innovation_covariance(k, k));
    }
    a.test_ratio = s.last.gate > 0 ? s.last.nis / s.last.gate : 0.0;
    a.fused = s.last.result == FuseResult::Fused;
    a.received = s.received;
    a.fused_count = s.fused;
    a.rejected_gate = s.rejected_gate;
    a.rejected_invalid = s.invalid;
    a.rejected_late = s.late;
    a.rejected_future = s.future;
    a.rejected_duplicate = s.duplicate;
    a.rejected_out_of_range = s.out_of_range;
    a.last_fused_utime = s.last_fused;
    a.stale = !valid_utime(now) || is_stale(i, now);
    if (a.stale) stale_names += (stale_names.empty() ? "" : ", ") + spec.name;
    msg.sensors.push_back(a);
  }
  if (!core_->initialized()) {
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

void EstimatorNode::flush() { publish_status_if_due(); }

}  // namespace kfloc::estimator

#include "kfloc/sensors/sensor_sampler.hpp"

namespace kfloc::sensors {
namespace {
// A truth sample older than this before an instant is treated as missing: at the
// 0.01 s step that is four lost SIM_TRUTH messages in a row.
constexpr double kMaxTruthGap = 0.05;  // s
// Sample instants resolved per truth message at most: a stream that starts far from the
// sampler's clock (a simulator restarted at a later time) is caught up over several
// messages, so one message never holds the process for long.
constexpr int kMaxInstantsPerTruth = 10000;
}  // namespace

SensorSampler::SensorSampler(const scenario::Scenario& scenario, const std::string& sensor_name)
    : params_(scenario.sensor(sensor_name)),
      sound_speed_(scenario.sound_speed),
      clock_(params_.period, params_.jitter_sigma,
             derive_seed(scenario.seed, params_.name + "/jitter")),
      truth_(kMaxTruthGap),
      source_(make_measurement_source(scenario, params_)) {
  advance_clock();
}

void SensorSampler::advance_clock() {
  next_instant_s_ = clock_.next();
  next_instant_ = to_utime(next_instant_s_);
}

void SensorSampler::push_truth(const scenario::TruthState& truth, std::vector<Measurement>& out) {
  if (!truth.finite() || !truth_.push(truth)) {
    ++counters_.truth_rejected;
    return;
  }
  source_->on_truth(truth);
  if (first_truth_ < 0) first_truth_ = truth.utime;
  for (int resolved = 0; next_instant_ <= truth.utime && resolved < kMaxInstantsPerTruth;
       ++resolved) {
    Measurement m;
    m.params = &params_;
    m.seq = clock_.index();
    m.utime = next_instant_;
    const double t = next_instant_s_;
    ++counters_.instants;
    const auto state = truth_.at(m.utime);
    source_->measure(t, state, m);  // called for every instant: streams stay aligned
    advance_clock();
    if (m.utime < first_truth_) {
      ++counters_.before_start;
      continue;
    }
    m.latency = params_.latency;
    if (!state) {
      ++counters_.no_truth;
      m.outcome = SampleOutcome::NoTruth;
    } else if (m.noise.dropped) {
      ++counters_.dropped;
      m.outcome = SampleOutcome::Dropout;
    } else {
      if (params_.time_of_flight) m.latency += m.clean[0] / sound_speed_;
      ++counters_.produced;
    }
    m.publish_utime = m.utime + to_utime(m.latency);
    out.push_back(std::move(m));
  }
}

}  // namespace kfloc::sensors

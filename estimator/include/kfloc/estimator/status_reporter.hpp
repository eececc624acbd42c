#pragma once
// STATUS_<name>: the estimator's health (INITIALIZING until the position has converged,
// DEGRADED while a sensor is stale, OK; LOST and RELOCALISING from a model that relocalises,
// track_state.hpp), each sensor's counts and last innovation, and when
// a status is due: at its own ticks of the data clock, and at once when something changed
// (a sensor turned stale or recovered, the filter (re)initialised or converged, the data
// clock jumped).

#include <cstdint>
#include <string>
#include <vector>

#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimator/input_counters.hpp"
#include "kfloc/estimator_status_t.hpp"

namespace kfloc::estimator {

struct StatusOptions {
  std::string name = "ekf";
  double status_rate = 2.0;  // Hz (simulated time); 0: only on changes
  // Health stays INITIALIZING after (re)initialisation until sqrt(trace) of the fused
  // position covariance is below this (m).
  double converged_position_sigma = 0.25;
};

class StatusReporter {
 public:
  StatusReporter(const EstimatorCore& core, const InputCounters& counters, StatusOptions options);

  // A measurement the engine took: its sensor is fresh as of the estimator's now.
  void accepted(const Measurement& m);
  // What the fuser made of it; `after_update` is the posterior when it was fused.
  void processed(const UpdateRecord& record, const Estimate* after_update);
  // After a jump of the data clock nothing measured on the old time base says anything
  // about freshness, and the status ticks start again from the new one.
  void new_time_base();
  // Wall time one message took to handle (s), for the latency fields.
  void processing_latency(double seconds);

  // Whether a status should go out now (advances the tick when it was the tick's turn).
  bool due();
  // The status as it would be published now, with sequence number `seq`.
  estimator_status_t status(std::int64_t seq) const;
  // A status went out: changes are judged against it from now on.
  void reported();
  // The status of an input silence: every sensor stale, and so reported.
  estimator_status_t idle_status(std::int64_t seq, double silent_s) const;
  void reported_idle();

 private:
  struct Freshness {
    bool seen = false;            // a measurement was accepted
    Utime last_heard = 0;         // the estimator's now when the last accepted one arrived
    Utime last_fused = 0;         // measurement time of the last fused one
    bool reported_stale = true;   // staleness in the last published status
    UpdateRecord last;            // the last update (fused or gated)
  };

  bool is_stale(std::size_t sensor, Utime now) const;
  bool converged() const;
  bool changed() const;

  const EstimatorCore& core_;
  const InputCounters& counters_;
  StatusOptions options_;
  std::vector<Freshness> sensors_;
  Utime next_status_ = -1;
  // The estimator's now at the first accepted measurement of the time base: a sensor not
  // heard yet is silent since then (so not stale in its first timeout), -1 before it.
  Utime listening_since_ = -1;
  double position_sigma_ = 0.0;  // of the last fused estimate, m (0: none since (re)init)
  bool reported_initialized_ = false, reported_converged_ = false;
  std::int64_t reported_resets_ = 0, reported_jumps_ = 0;
  TrackState reported_track_ = TrackState::Tracking;
  std::int64_t reported_relocalisations_ = 0;
  double latency_sum_ = 0.0, latency_max_ = 0.0;
  std::int64_t latency_count_ = 0;
};

}  // namespace kfloc::estimator

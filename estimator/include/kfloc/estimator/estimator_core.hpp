#pragma once
// The estimator as the runtime sees it: a model-agnostic interface over
// FusionEngine<SomeFuser<Ekf|Ukf>>. The runtime (LCM node, replay) only talks to this;
// vehicle models plug in through the registry in model_registry.hpp by configuration.

#include <memory>
#include <string>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/estimator/fusion_records.hpp"
#include "kfloc/estimator/sensor_spec.hpp"
#include "kfloc/estimator/track_state.hpp"

namespace kfloc::estimator {

// Receives what the engine produces as it fuses.
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  // A measurement at t is about to be fused in order: the filter is still at the previous
  // fused time, so predictions up to t can be published now.
  virtual void on_time(Utime /*t*/) {}
  // After each processed measurement; `after_update` is the posterior when it was fused:
  // the state at the newest fused time, which includes it (later than record.utime when a
  // late measurement rewound the filter).
  virtual void on_record(const UpdateRecord& record, const Estimate* after_update) = 0;
};

class EstimatorCore {
 public:
  virtual ~EstimatorCore() = default;
  // Fuses m at once (re-fusing the horizon after it when it is late); the records and
  // estimates go to `sink` before it returns.
  virtual FuseResult push(const Measurement& m, RecordSink& sink) = 0;
  // Prediction of the current filter (at fused_until()) to time t >= fused_until() (false
  // while uninitialised).
  virtual bool estimate_at(Utime t, Estimate& out) const = 0;
  virtual bool initialized() const = 0;
  virtual Utime newest() const = 0;
  virtual Utime fused_until() const = 0;
  // Late arrivals that rewound the filter, and the measurements fused again for them.
  virtual std::int64_t rewinds() const = 0;
  virtual std::int64_t refused() const = 0;
  // Confirmed jumps of the data clock, each of which restarted the engine.
  virtual std::int64_t clock_jumps() const = 0;
  virtual std::int64_t resets() const = 0;
  // Loss of track and relocalisation (track_state.hpp): models without it always track.
  virtual TrackState track_state() const { return TrackState::Tracking; }
  virtual std::int64_t relocalisations() const { return 0; }
  virtual const std::vector<std::string>& state_names() const = 0;
  virtual const std::vector<SensorSpec>& sensors() const = 0;
  virtual const std::string& model() const = 0;
  // The world frame of position and attitude ("ned" or "floor", docs/messages.md).
  virtual const char* frame() const = 0;
  virtual const std::string& algorithm() const = 0;
  // A copy in the same state: the fuzz harness builds an estimator once and starts each
  // input from a fresh copy (as cheap as a copy of the horizon) instead of building anew.
  virtual std::unique_ptr<EstimatorCore> clone() const = 0;
};

// Builds the estimator for `algorithm` ("ekf" or "ukf") from the scenario's section named
// `section` (default `estimator`; a scenario may hold several, e.g. one per experiment)
// and the parts of the scenario the model needs (beacon or landmark positions).
// Throws ConfigError with file, key and line on bad configuration.
std::unique_ptr<EstimatorCore> make_estimator(const Config& scenario, const std::string& algorithm,
                                              const std::string& section = "estimator");

}  // namespace kfloc::estimator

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

namespace kfloc::estimator {

// Receives what the engine produced, in time order.
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  // After each processed measurement; `after_update` is the posterior when it was fused.
  virtual void on_record(const UpdateRecord& record, const Estimate* after_update) = 0;
};

class EstimatorCore {
 public:
  virtual ~EstimatorCore() = default;
  virtual FuseResult push(const Measurement& m) = 0;
  virtual void advance(RecordSink& sink) = 0;
  virtual void flush(RecordSink& sink) = 0;
  // Prediction of the current filter to time t (false while uninitialised).
  virtual bool estimate_at(Utime t, Estimate& out) const = 0;
  virtual bool initialized() const = 0;
  virtual Utime newest() const = 0;
  virtual Utime fused_until() const = 0;
  // Confirmed jumps of the data clock, each of which restarted the engine.
  virtual std::int64_t clock_jumps() const = 0;
  virtual std::int64_t resets() const = 0;
  virtual const std::vector<std::string>& state_names() const = 0;
  virtual const std::vector<SensorSpec>& sensors() const = 0;
  virtual const std::string& model() const = 0;
  virtual const std::string& algorithm() const = 0;
};

// Builds the estimator for `algorithm` ("ekf" or "ukf") from the scenario's section named
// `section` (default `estimator`; a scenario may hold several, e.g. one per experiment)
// and the parts of the scenario the model needs (beacon or landmark positions).
// Throws ConfigError with file, key and line on bad configuration.
std::unique_ptr<EstimatorCore> make_estimator(const Config& scenario, const std::string& algorithm,
                                              const std::string& section = "estimator");

}  // namespace kfloc::estimator

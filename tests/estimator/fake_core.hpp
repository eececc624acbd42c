#pragma once
// An EstimatorCore whose answers the test sets: for the units around the engine (status,
// publishing) without running a filter.

#include <memory>
#include <string>
#include <vector>

#include "kfloc/estimator/estimator_core.hpp"

namespace kfloc::estimator::testing {

class FakeCore final : public EstimatorCore {
 public:
  explicit FakeCore(std::vector<SensorSpec> sensors) : sensors_(std::move(sensors)) {}

  FuseResult push(const Measurement&, RecordSink&) override { return FuseResult::Input; }
  bool estimate_at(Utime, Estimate&) const override { return false; }
  bool initialized() const override { return initialized_; }
  Utime newest() const override { return newest_; }
  Utime fused_until() const override { return newest_; }
  std::int64_t rewinds() const override { return 0; }
  std::int64_t refused() const override { return 0; }
  std::int64_t clock_jumps() const override { return jumps_; }
  std::int64_t resets() const override { return resets_; }
  const std::vector<std::string>& state_names() const override { return names_; }
  const std::vector<SensorSpec>& sensors() const override { return sensors_; }
  const std::string& model() const override { return model_; }
  const char* frame() const override { return "ned"; }
  const std::string& algorithm() const override { return algorithm_; }
  std::unique_ptr<EstimatorCore> clone() const override {
    return std::make_unique<FakeCore>(*this);
  }

  bool initialized_ = false;
  Utime newest_ = kInvalidUtimeForTests;
  std::int64_t jumps_ = 0, resets_ = 0;
  std::vector<std::string> names_{"x", "y", "z"};

  static constexpr Utime kInvalidUtimeForTests = -1;

 private:
  std::vector<SensorSpec> sensors_;
  std::string model_ = "fake", algorithm_ = "ekf";
};

inline SensorSpec sensor_spec(const std::string& name, SensorKind kind, double stale_timeout) {
  SensorSpec s;
  s.name = name;
  s.channel = "SENSOR_" + name;
  s.kind = kind;
  s.stale_timeout = stale_timeout;
  s.limits = default_limits(kind);
  return s;
}

}  // namespace kfloc::estimator::testing

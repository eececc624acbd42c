#pragma once
// EstimatorCore over FusionEngine<Fuser>: the one place where a vehicle model's fuser
// becomes the runtime's model-agnostic estimator. A new model adds a Fuser and one line in
// the registry (make_estimator.cpp); the engine and the runtime stay untouched.

#include <algorithm>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimator/fusion_engine.hpp"

namespace kfloc::estimator {

template <class Fuser>
class EngineCore final : public EstimatorCore {
 public:
  EngineCore(Fuser fuser, EngineOptions options,
             std::vector<SensorSpec> sensors, std::string model, std::string algorithm)
      : engine_(std::move(fuser), with_confirmations(options, sensors.size())),
        sensors_(std::move(sensors)),
        model_(std::move(model)),
        algorithm_(std::move(algorithm)),
        names_(Fuser::state_names()) {}

  FuseResult push(const Measurement& m, RecordSink& sink) override {
    Forward forward{engine_.fuser(), sink, est_};
    return engine_.push(m, forward);
  }
  bool estimate_at(Utime t, Estimate& out) const override {
    return engine_.fuser().estimate_at(t, out);
  }
  bool initialized() const override { return engine_.fuser().initialized(); }
  Utime newest() const override { return engine_.newest(); }
  Utime fused_until() const override { return engine_.fused_until(); }
  std::int64_t rewinds() const override { return engine_.rewinds(); }
  std::int64_t refused() const override { return engine_.refused(); }
  std::int64_t clock_jumps() const override { return engine_.clock_jumps(); }
  std::int64_t resets() const override { return engine_.fuser().resets(); }
  TrackState track_state() const override {
    if constexpr (kRelocalises) {
      return engine_.fuser().track_state();
    } else {
      return TrackState::Tracking;
    }
  }
  std::int64_t relocalisations() const override {
    if constexpr (kRelocalises) {
      return engine_.fuser().relocalisations();
    } else {
      return 0;
    }
  }
  const std::vector<std::string>& state_names() const override { return names_; }
  const std::vector<SensorSpec>& sensors() const override { return sensors_; }
  const std::string& model() const override { return model_; }
  const char* frame() const override { return Fuser::frame(); }
  const std::string& algorithm() const override { return algorithm_; }
  std::unique_ptr<EstimatorCore> clone() const override {
    return std::make_unique<EngineCore>(*this);
  }

  const FusionEngine<Fuser>& engine() const { return engine_; }

 private:
  template <class F, class = void>
  struct Relocalises : std::false_type {};
  template <class F>
  struct Relocalises<F, std::void_t<decltype(std::declval<const F&>().track_state())>>
      : std::true_type {};
  static constexpr bool kRelocalises = Relocalises<Fuser>::value;

  // Hands each record to the sink, with the posterior (at the newest fused time) when the
  // measurement was fused.
  struct Forward {
    const Fuser& fuser;
    RecordSink& sink;
    Estimate& est;
    void on_time(Utime t) const { sink.on_time(t); }
    void on_record(const UpdateRecord& r, Utime end) const {
      if (r.result == FuseResult::Fused && fuser.estimate_at(end, est)) {
        sink.on_record(r, &est);
      } else {
        sink.on_record(r, nullptr);
      }
    }
  };

  // A clock jump cannot need more sensors to confirm it than there are.
  static EngineOptions with_confirmations(EngineOptions o, std::size_t sensors) {
    o.clock.confirmations =
        std::max(1, std::min(o.clock.confirmations, static_cast<int>(sensors)));
    return o;
  }

  FusionEngine<Fuser> engine_;
  std::vector<SensorSpec> sensors_;
  std::string model_, algorithm_;
  std::vector<std::string> names_;
  Estimate est_;
};

}  // namespace kfloc::estimator

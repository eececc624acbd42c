#pragma once
// What turns the truth at a sample instant into a measurement: the sensor model plus its
// noise. SensorSampler owns the timing (jittered instants, truth propagated to them,
// latency) and asks its source for the value: the clean model of the kind (its row,
// sensor_models.hpp) plus NoiseChannel, or the kind's own source (the odometry's
// WheelOdometrySource, wheel_odometry.hpp; the LRF's LrfSource, lrf.hpp).

#include <memory>
#include <optional>

#include "kfloc/scenario/truth_state.hpp"
#include "kfloc/sensors/measurement.hpp"

namespace kfloc::scenario {
struct Scenario;
}  // namespace kfloc::scenario

namespace kfloc::sensors {

class MeasurementSource {
 public:
  virtual ~MeasurementSource() = default;
  // Every accepted truth sample, in time order, before the instants it resolves.
  virtual void on_truth(const scenario::TruthState& /*truth*/) {}
  // Fills m.clean, m.noise (and the LRF ids / odometry interval) for the instant t (s);
  // `state` is the truth at t, nullopt when there is none. Sets m.noise.dropped for a
  // sample that is not published.
  virtual void measure(double t, const std::optional<scenario::TruthState>& state,
                       Measurement& m) = 0;
};

std::unique_ptr<MeasurementSource> make_measurement_source(const scenario::Scenario& scenario,
                                                           const scenario::SensorParams& params);

}  // namespace kfloc::sensors

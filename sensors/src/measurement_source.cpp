#include "kfloc/sensors/measurement_source.hpp"

#include "kfloc/scenario/scenario.hpp"
#include "kfloc/sensors/lrf.hpp"
#include "kfloc/sensors/sensor_models.hpp"
#include "kfloc/sensors/wheel_odometry.hpp"

namespace kfloc::sensors {
namespace {

// The underwater sensors: a clean model and the generic noise pipeline.
class ChannelSource : public MeasurementSource {
 public:
  ChannelSource(const scenario::Scenario& scenario, const scenario::SensorParams& p)
      : kind_(p.kind), anchor_(scenario.anchor_position(p)), noise_(p, scenario.seed) {}

  void measure(double t, const std::optional<scenario::TruthState>& state, Measurement& m) override {
    m.clean = state ? clean_measurement(kind_, *state, anchor_)
                    : Eigen::VectorXd::Zero(scenario::channel_count(kind_));
    m.noise = noise_.apply(t, m.clean);  // drawn even without truth: streams stay aligned
    m.anchor = anchor_;
  }

 private:
  scenario::SensorKind kind_;
  Eigen::Vector3d anchor_;  // a range's beacon, the USBL's transceiver
  NoiseChannel noise_;
};

}  // namespace

std::unique_ptr<MeasurementSource> make_measurement_source(const scenario::Scenario& scenario,
                                                           const scenario::SensorParams& p) {
  switch (p.kind) {
    case scenario::SensorKind::odometry: return std::make_unique<WheelOdometrySource>(p, scenario.seed);
    case scenario::SensorKind::lrf: return std::make_unique<LrfSource>(p, scenario.world, scenario.seed);
    default: return std::make_unique<ChannelSource>(scenario, p);
  }
}

}  // namespace kfloc::sensors

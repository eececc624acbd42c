#include "kfloc/sensors/measurement_source.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "kfloc/scenario/scenario.hpp"
#include "kfloc/sensors/sensor_models.hpp"

namespace kfloc::sensors {
namespace {

// The kinds without a source of their own: a clean model and the generic noise pipeline.
class ChannelSource : public MeasurementSource {
 public:
  ChannelSource(const scenario::Scenario& scenario, const scenario::SensorParams& p)
      : kind_(p.kind), anchor_(scenario.anchor_position(p)), noise_(p, scenario.seed) {
    if (draws_unit_errors(p)) log_unit(p, scenario.seed);
  }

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

  static auto joined(const Eigen::VectorXd& v) {
    return fmt::join(v.data(), v.data() + v.size(), ", ");
  }
  // The drawn unit is in no message (SIM_NOISE's bias holds the constant, not the scale
  // factor): say it once, so a run can be checked against what it drew.
  void log_unit(const scenario::SensorParams& p, std::uint64_t seed) const {
    const UnitErrors& u = noise_.unit();
    spdlog::info("{}: seed {} drew its unit: constant bias [{:.6g}] (mean [{:.6g}], sigma "
                 "[{:.6g}]), scale factor {:.6g} (mean {:g}, sigma {:g})",
                 p.name, seed, joined(u.bias), joined(p.bias.constant),
                 joined(p.bias.constant_sigma), u.scale_factor, p.scale_factor,
                 p.scale_factor_sigma);
  }
};

}  // namespace

std::unique_ptr<MeasurementSource> make_measurement_source(const scenario::Scenario& scenario,
                                                           const scenario::SensorParams& p) {
  if (const auto make_source = kind_model(p.kind).make_source) return make_source(scenario, p);
  return std::make_unique<ChannelSource>(scenario, p);
}

}  // namespace kfloc::sensors

// Builds the underwater estimator from the scenario (estimator section + beacon positions).
#include <memory>

#include "kfloc/estimator/model_registry.hpp"
#include "kfloc/estimator/noise_config.hpp"
#include "kfloc/estimator/section_config.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"

namespace kfloc::estimator {
namespace {

using Process = models::UnderwaterProcess;

SensorKind read_kind(const Config& sensor) {
  const std::string type =
      sensor.get_choice("type", {"attitude", "velocity", "depth", "range"});
  if (type == "attitude") return SensorKind::Attitude;
  if (type == "velocity") return SensorKind::Velocity;
  if (type == "depth") return SensorKind::Depth;
  return SensorKind::Range;
}

Eigen::Vector3d beacon_position(const Config& scenario, int id, const Config& sensor) {
  for (const auto& b : scenario.sequence("beacons")) {
    if (b.get<int>("id") == id) {
      const Eigen::VectorXd p = b.get_vector("position", 3);
      return p;
    }
  }
  sensor.fail("beacon", "names beacon " + std::to_string(id) + ", which `beacons` does not list");
}

}  // namespace

std::unique_ptr<EstimatorCore> make_underwater_estimator(const Config& scenario,
                                                         const Config& section,
                                                         const std::string& algorithm) {
  UnderwaterParams params;
  const Config process = section.child("process");
  const Eigen::MatrixXd accel = process.get_covariance("acceleration_noise", 3);
  params.process = Process(accel, false);
  params.max_predict_step = process.get_positive("max_step", params.max_predict_step);
  params.gate_probability = section.get<double>("gate_probability", params.gate_probability);
  if (!(params.gate_probability > 0.0 && params.gate_probability <= 1.0)) {
    section.fail("gate_probability", "must be in (0, 1]");
  }
  if (const auto init = section.optional_child("initialisation")) {
    params.init_window = to_utime(init->get_positive("window", 1.0));
    params.init_velocity_sigma = init->get_positive("velocity_sigma", params.init_velocity_sigma);
    params.init_position_sigma_floor =
        init->get_nonnegative("position_sigma_floor", params.init_position_sigma_floor);
  }
  params.max_consecutive_range_rejections =
      section.get<int>("max_consecutive_range_rejections", params.max_consecutive_range_rejections);

  std::vector<SensorSpec> specs;
  const Config sensors = section.child("sensors");
  for (const auto& name : sensors.keys()) {
    const Config s = sensors.child(name);
    SensorSpec spec;
    spec.name = name;
    spec.channel = s.get<std::string>("channel");
    spec.kind = read_kind(s);
    spec.stale_timeout = s.get_positive("stale_timeout", 1.0);
    const int index = static_cast<int>(specs.size());
    switch (spec.kind) {
      case SensorKind::Attitude:
        break;
      case SensorKind::Velocity:
        params.dvl_noise = read_noise<3>(s.child("noise"));
        break;
      case SensorKind::Depth:
        params.depth_noise = read_noise<1>(s.child("noise"));
        break;
      case SensorKind::Range: {
        spec.id = s.get<int>("beacon");
        if (params.beacons.size() >= UnderwaterParams::kMaxBeacons) {
          s.fail("beacon", "more than " + std::to_string(UnderwaterParams::kMaxBeacons) +
                               " beacons are not supported");
        }
        UnderwaterParams::Beacon b;
        b.sensor = index;
        b.id = spec.id;
        b.model = models::RangeToBeacon(beacon_position(scenario, spec.id, s));
        b.noise = read_noise<1>(s.child("noise"));
        params.beacons.push_back(b);
        break;
      }
      default:
        break;
    }
    specs.push_back(spec);
  }

  return make_engine_core<UnderwaterFuser, Process>(
      algorithm, read_unscented_params(section), std::move(params), std::move(specs),
      read_engine_options(section, 0.3), "underwater");
}

}  // namespace kfloc::estimator

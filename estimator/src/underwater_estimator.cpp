// Builds the underwater estimator from the scenario (estimator section + beacon positions).
#include <memory>

#include "kfloc/estimator/model_registry.hpp"
#include "kfloc/estimator/section_config.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"

namespace kfloc::estimator {
namespace {

// One Gauss-Markov term: {sigma, tau} (sigma a list of n values for a vector sensor).
std::vector<models::GaussMarkov> read_gauss_markov(const Config& errors, const std::string& key,
                                                   int n) {
  const Config term = errors.child(key);
  const double tau = term.get_positive("tau");
  std::vector<models::GaussMarkov> out;
  const Eigen::VectorXd sigma =
      n == 1 ? Eigen::VectorXd::Constant(1, term.get_positive("sigma")) : term.get_vector("sigma", n);
  for (int i = 0; i < n; ++i) {
    if (!(sigma[i] > 0.0)) term.fail("sigma", "must be > 0 (omit `sensor_errors` for none)");
    out.push_back({sigma[i], tau});
  }
  return out;
}

// `sensor_errors` (docs/models.md): the DVL, depth and common range errors as states, with
// `ahrs` the AHRS's attitude error (roll, pitch, yaw) too, and with `depth_2` a second depth
// error.
models::SensorErrors read_sensor_errors(const Config& errors, bool attitude, bool second_depth) {
  models::SensorErrors e;
  const auto dvl = read_gauss_markov(errors, "dvl", 3);
  for (int axis = 0; axis < 3; ++axis) e.dvl(axis) = dvl[static_cast<std::size_t>(axis)];
  e.depth() = read_gauss_markov(errors, "depth", 1)[0];
  e.range() = read_gauss_markov(errors, "range", 1)[0];
  if (attitude) {
    const auto ahrs = read_gauss_markov(errors, "ahrs", 3);
    for (int axis = 0; axis < 3; ++axis) e.attitude(axis) = ahrs[static_cast<std::size_t>(axis)];
  }
  if (second_depth) e.second_depth() = read_gauss_markov(errors, "depth_2", 1)[0];
  return e;
}

// N = 6 (vehicle), 11 (and sensor errors), 14 (and attitude errors) or 15 (and a second
// depth error): the rest of the section is the same.
template <int N>
std::unique_ptr<EstimatorCore> make_underwater(const Config& scenario, const Config& section,
                                               const std::string& algorithm) {
  using Process = models::UnderwaterProcessT<N>;
  UnderwaterParamsT<N> params;
  const Config process = section.child("process");
  const Eigen::MatrixXd accel = process.get_covariance("acceleration_noise", 3);
  models::SensorErrors errors;
  if constexpr (Process::kHasSensorErrors) {
    errors = read_sensor_errors(section.child("sensor_errors"), Process::kHasAttitudeErrors,
                                Process::kHasSecondDepthError);
  }
  // The turn term of Q (docs/models.md, "Process model"): k, or k per body axis; 0 (off)
  // unless configured.
  Eigen::Vector3d turn_noise = Eigen::Vector3d::Zero();
  if (process.has("turn_noise") && process.node()["turn_noise"].IsSequence()) {
    turn_noise = process.get_vector("turn_noise", 3);
    if ((turn_noise.array() < 0.0).any()) process.fail("turn_noise", "must be >= 0");
  } else {
    turn_noise.setConstant(process.get_nonnegative("turn_noise", 0.0));
  }
  params.process = Process(accel, false, errors, turn_noise);
  params.turn_rate_smoothing =
      process.get_nonnegative("turn_rate_smoothing", params.turn_rate_smoothing);
  params.max_predict_step = process.get_positive("max_step", params.max_predict_step);
  params.max_predict_gap = process.get_positive("max_gap", params.max_predict_gap);
  if (params.max_predict_gap > 3600.0) process.fail("max_gap", "must be <= 3600 s");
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
  // Each kind's limit on refusals in a row: a key of the section, not of the sensor entry, so
  // that a scenario without the sensor keeps it.
  for (std::size_t k = 0; k < kSensorKindCount; ++k) {
    const RejectionLimit& limit = kind_info(static_cast<SensorKind>(k)).rejection_limit;
    if (limit.key == nullptr) continue;
    int& value = params.max_consecutive_rejections[k];
    value = section.get<int>(limit.key, limit.default_limit);
    if (value < 1) section.fail(limit.key, "must be >= 1");
  }

  // Each sensor's kind by its `type`; the kind's row reads its own keys.
  const std::vector<std::string> types = kind_names("underwater");
  std::vector<SensorSpec> specs;
  const Config sensors = section.child("sensors");
  for (const auto& name : sensors.keys()) {
    const Config s = sensors.child(name);
    const SensorKind kind = kind_named(s.get_choice("type", types));
    SensorSpec spec = read_sensor_spec(s, name, kind);
    if (params.sensors.size() >= UnderwaterSensorSettings::kMaxSensors) {
      sensors.fail(name, "more than " + std::to_string(UnderwaterSensorSettings::kMaxSensors) +
                             " sensors are not supported");
    }
    params.sensors.emplace_back().kind = kind;
    if (const auto read_keys = kind_info(kind).read_underwater_keys) {
      read_keys(s, scenario, static_cast<int>(specs.size()), spec, params);
    }
    specs.push_back(spec);
  }

  return make_engine_core<UnderwaterFuser, Process>(
      algorithm, read_filter_settings(section), std::move(params), std::move(specs),
      read_engine_options(section, 0.3), "underwater");
}

}  // namespace

std::unique_ptr<EstimatorCore> make_underwater_estimator(const Config& scenario,
                                                         const Config& section,
                                                         const std::string& algorithm) {
  if (section.has("sensor_errors")) {
    const Config errors = section.child("sensor_errors");
    // The models nest: a second depth error is a state of the 15-state model only.
    if (errors.has("depth_2")) {
      if (!errors.has("ahrs")) {
        errors.fail("depth_2", "needs `ahrs` too (the 15-state model: docs/models.md)");
      }
      return make_underwater<models::uw::kTwoDepthErrorStateDim>(scenario, section, algorithm);
    }
    if (errors.has("ahrs")) {
      return make_underwater<models::uw::kAttitudeErrorStateDim>(scenario, section, algorithm);
    }
    return make_underwater<models::uw::kSensorErrorStateDim>(scenario, section, algorithm);
  }
  return make_underwater<models::uw::kStateDim>(scenario, section, algorithm);
}

}  // namespace kfloc::estimator

// Builds the indoor estimator from the scenario (an estimator section + world.landmarks).
//
//   estimator:
//     model: indoor
//     lag: 0.1                    # s, fusion horizon;  queue_capacity: 4096
//     gate_probability: 0.999     # chi-square gate of the landmark updates
//     association: id | nearest   # observations without id: dropped | nearest neighbour
//     process:
//       track: 0.5                # nominal wheel track, m (the input's dth = (dr - dl) / track)
//       wheel_sigma: 0.01         # m/sqrt(m): sd of one wheel's travel error after 1 m
//       wheel_correlation: 0.0    # correlation of the two wheels' errors
//       per_metre: [0.0, 0.0]     # extra covariance of (ds, dth) per metre: sds or 2x2 matrix
//       per_second: [0.0, 0.0]    # extra covariance of (ds, dth) per second
//       diagonal: false           # drop the off-diagonal term of the motion covariance
//       odometry_timeout: 0.5     # s without odometry: the robot is taken to be at rest
//       extrapolation:            # while no odometry covers the motion (docs/models.md):
//         acceleration: 0.05      #   sd of the accelerations, m/s^2 and rad/s^2
//         angular_acceleration: 0.15
//         max_speed: 1.0          #   after odometry_timeout: at rest, but maybe moving at up
//         max_turn_rate: 0.8      #   to these, m/s and rad/s (default 0)
//     initial: {position: [x, y], heading: th, covariance: [sx, sy, sth]}   # sds or 3x3
//     ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
//     sensors:
//       odometry: {channel: SENSOR_ODOMETRY, type: odometry}
//       lrf: {channel: SENSOR_LRF, type: landmark, noise: {covariance: ..., form: ..., slope: ...}}
#include <memory>
#include <set>

#include "kfloc/estimator/indoor_fuser.hpp"
#include "kfloc/estimator/model_registry.hpp"
#include "kfloc/estimator/noise_config.hpp"
#include "kfloc/estimator/section_config.hpp"

namespace kfloc::estimator {
namespace {

using Process = models::DiffDriveProcess;

std::vector<models::RangeBearing> read_landmarks(const Config& scenario) {
  std::vector<models::RangeBearing> out;
  std::set<int> ids;
  const Config world = scenario.child("world");
  for (const auto& lm : world.sequence("landmarks")) {
    const int id = lm.get<int>("id");
    if (id < 0) lm.fail("id", "must be >= 0 (-1 marks an unassociated observation)");
    if (!ids.insert(id).second) lm.fail("id", "is used by two landmarks");
    const Eigen::VectorXd p = lm.get_vector("position", 2);
    out.emplace_back(id, Eigen::Vector2d(p[0], p[1]));
  }
  return out;
}

Process read_process(const Config& process, double& odometry_timeout) {
  models::OdometryNoise noise;
  const double track = process.get_positive("track");
  noise.wheel_sigma = process.get_nonnegative("wheel_sigma", noise.wheel_sigma);
  noise.wheel_correlation = process.get<double>("wheel_correlation", noise.wheel_correlation);
  if (!(std::abs(noise.wheel_correlation) < 1.0)) {
    process.fail("wheel_correlation", "must be in (-1, 1)");
  }
  if (process.has("per_metre")) noise.per_metre = process.get_covariance("per_metre", 2, false);
  if (process.has("per_second")) noise.per_second = process.get_covariance("per_second", 2, false);
  noise.diagonal = process.get<bool>("diagonal", noise.diagonal);
  if (const auto e = process.optional_child("extrapolation")) {
    noise.extrapolation_acceleration = e->get_nonnegative("acceleration");
    noise.extrapolation_angular_acceleration = e->get_nonnegative("angular_acceleration");
    noise.stale_speed = e->get_nonnegative("max_speed", 0.0);
    noise.stale_turn_rate = e->get_nonnegative("max_turn_rate", 0.0);
  }
  odometry_timeout = process.get_positive("odometry_timeout", odometry_timeout);
  noise.stale_after = odometry_timeout;
  return Process(track, noise);
}

void read_initial(const Config& initial, IndoorParams& params) {
  const Eigen::VectorXd p = initial.get_vector("position", 2);
  params.initial_state = filter::State<3>(p[0], p[1], initial.get<double>("heading"));
  params.initial_covariance = initial.get_covariance("covariance", 3);
}

}  // namespace

std::unique_ptr<EstimatorCore> make_indoor_estimator(const Config& scenario,
                                                     const Config& section,
                                                     const std::string& algorithm) {
  IndoorParams params;
  params.process = read_process(section.child("process"), params.odometry_timeout);
  params.landmarks = read_landmarks(scenario);
  params.gate_probability = section.get<double>("gate_probability", params.gate_probability);
  if (!(params.gate_probability > 0.0 && params.gate_probability <= 1.0)) {
    section.fail("gate_probability", "must be in (0, 1]");
  }
  params.association = section.get_choice("association", {"id", "nearest"}, "id") == "nearest"
                           ? AssociationMode::Nearest
                           : AssociationMode::Id;
  read_initial(section.child("initial"), params);

  std::vector<SensorSpec> specs;
  bool have_odometry = false, have_lrf = false;
  const Config sensors = section.child("sensors");
  for (const auto& name : sensors.keys()) {
    const Config s = sensors.child(name);
    const std::string type = s.get_choice("type", {"odometry", "landmark"});
    const SensorSpec spec = read_sensor_spec(
        s, name, type == "odometry" ? SensorKind::Odometry : SensorKind::Landmark);
    if (spec.kind == SensorKind::Odometry) {
      if (have_odometry) s.fail("type", "a second odometry sensor is not supported");
      have_odometry = true;
    } else {
      if (have_lrf) s.fail("type", "a second landmark sensor is not supported");
      have_lrf = true;
      params.lrf_noise = read_noise<2>(s.child("noise"));
    }
    specs.push_back(spec);
  }
  if (!have_odometry) section.fail("sensors", "needs a sensor of type odometry (the motion input)");

  return make_engine_core<IndoorFuser, Process>(
      algorithm, read_filter_settings(section), std::move(params), std::move(specs),
      read_engine_options(section, 0.1), "indoor");
}

}  // namespace kfloc::estimator

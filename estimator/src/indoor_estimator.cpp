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
//     initial: unknown            # or no prior: global localisation (needs relocalisation)
//     relocalisation:             # loss detection and relocalisation (docs/models.md);
//       enabled: true             #   optional section, every key required when present
//       loss: {min_observations: 3, min_fused_fraction: 0.5, scans: 5}
//       confirm_scans: 3          # good scans after a relocalisation: tracking again
//       keep_distance: 0.5        # m and deg: a relocalised pose this close to the filter's
//       keep_angle_deg: 5.0       #   keeps the track (the loss was a false alarm)
//       max_hypotheses: 2000      # scored per scan (bounds the cost)
//       min_inliers: 4            # observations the accepted pose explains, at least
//       min_inlier_fraction: 0.5  #   and this fraction of the scan
//       margin: 1                 # inliers over any distinct other pose
//       min_baseline: 1.0         # m between the two observations of a hypothesis
//       pair_tolerance: 0.3       # m (+ inlier_slope x the two ranges): pair separations agree
//       inlier_distance: 0.3      # m (+ inlier_slope x range): an observation is explained
//       inlier_slope: 0.05
//       distinct_distance: 1.0    # m, and
//       distinct_angle_deg: 17.0  #   deg: poses further apart are different answers
//       covariance_inflation: 4.0 # P = inflation x Gauss-Newton covariance of the pose
//       min_position_sigma: 0.05  #   + diag(0.05^2, 0.05^2, (1 deg)^2)
//       min_heading_sigma_deg: 1.0
//       noise: {covariance: ..., form: ..., slope: ...}   # optional: the LRF noise the
//                                 #   relocaliser scores and fits with (default: the filter's)
//     ukf: {alpha: 1.0, beta: 2.0, kappa: 0.0}
//     sensors:
//       odometry: {channel: SENSOR_ODOMETRY, type: odometry}
//       lrf: {channel: SENSOR_LRF, type: landmark, noise: {covariance: ..., form: ..., slope: ...}}
#include <cmath>
#include <memory>
#include <string>
#include <set>

#include "kfloc/estimator/indoor_fuser.hpp"
#include "kfloc/estimator/model_registry.hpp"
#include "kfloc/estimator/noise_config.hpp"
#include "kfloc/estimator/section_config.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"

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

int get_int_in(const Config& c, const std::string& key, int lo, int hi) {
  const int v = c.get<int>(key);
  if (v < lo || v > hi) {
    c.fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

double get_fraction(const Config& c, const std::string& key) {
  const double v = c.get<double>(key);
  if (!(v > 0.0 && v <= 1.0)) c.fail(key, "must be in (0, 1]");
  return v;
}

void read_relocalisation(const Config& r, IndoorParams& params) {
  params.relocalisation = r.get<bool>("enabled");
  const Config loss = r.child("loss");
  params.loss.min_observations = get_int_in(loss, "min_observations", 1, 1000);
  params.loss.min_fused_fraction = get_fraction(loss, "min_fused_fraction");
  params.loss.scans = get_int_in(loss, "scans", 1, 1000);
  params.confirm_scans = get_int_in(r, "confirm_scans", 1, 1000);
  params.keep_distance = r.get_nonnegative("keep_distance");
  params.keep_angle = r.get_nonnegative("keep_angle_deg") * M_PI / 180.0;
  models::RelocaliserParams& p = params.relocaliser;
  p.max_hypotheses = get_int_in(r, "max_hypotheses", 1, 1000000);
  p.min_inliers = get_int_in(r, "min_inliers", 2, models::LandmarkRelocaliser::kMaxObservations);
  p.min_inlier_fraction = get_fraction(r, "min_inlier_fraction");
  p.margin = get_int_in(r, "margin", 0, models::LandmarkRelocaliser::kMaxObservations);
  p.min_baseline = r.get_nonnegative("min_baseline");
  p.pair_tolerance = r.get_positive("pair_tolerance");
  p.inlier_distance = r.get_positive("inlier_distance");
  p.inlier_slope = r.get_nonnegative("inlier_slope");
  p.distinct_distance = r.get_positive("distinct_distance");
  p.distinct_angle = r.get_positive("distinct_angle_deg") * M_PI / 180.0;
  p.covariance_inflation = r.get_positive("covariance_inflation");
  if (p.covariance_inflation < 1.0) r.fail("covariance_inflation", "must be >= 1");
  p.min_position_sigma = r.get_nonnegative("min_position_sigma");
  p.min_heading_sigma = r.get_nonnegative("min_heading_sigma_deg") * M_PI / 180.0;
  if (r.has("noise")) params.relocaliser_noise = read_noise<2>(r.child("noise"));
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
  if (const auto r = section.optional_child("relocalisation")) read_relocalisation(*r, params);
  const YAML::Node initial = section.node()["initial"];
  if (initial && initial.IsScalar()) {
    section.get_choice("initial", {"unknown"});
    if (!params.relocalisation) {
      section.fail("initial", "unknown (global localisation) needs relocalisation.enabled: true");
    }
    params.global_start = true;
  } else {
    read_initial(section.child("initial"), params);
  }

  const std::vector<std::string> types = kind_names("indoor");
  std::vector<SensorSpec> specs;
  bool have_odometry = false, have_lrf = false;
  const Config sensors = section.child("sensors");
  for (const auto& name : sensors.keys()) {
    const Config s = sensors.child(name);
    const SensorSpec spec = read_sensor_spec(s, name, kind_named(s.get_choice("type", types)));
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

#include "kfloc/scenario/indoor_sensor_params.hpp"

#include <cmath>

#include "kfloc/common/yaml_emit.hpp"

namespace kfloc::scenario {
namespace {
constexpr double kDeg = M_PI / 180.0;

double probability(const Config& c, const std::string& key, double fallback) {
  const double p = c.get<double>(key, fallback);
  if (!(p >= 0.0 && p <= 1.0)) c.fail(key, "must be a probability in [0, 1]");
  return p;
}

double correlation(const Config& c, const std::string& key, double fallback) {
  const double r = c.get<double>(key, fallback);
  if (!(r > -1.0 && r < 1.0)) c.fail(key, "must be a correlation coefficient in (-1, 1)");
  return r;
}

// A per-wheel pair: one number for both wheels or [left, right].
Eigen::Vector2d pair(const Config& c, const std::string& key, const Eigen::Vector2d& fallback) {
  if (!c.has(key)) {
    c.ignore(key);
    return fallback;
  }
  return c.node()[key].IsScalar() ? Eigen::Vector2d::Constant(c.get<double>(key))
                                  : Eigen::Vector2d(c.get_vector(key, 2));
}

void read_odometry(const Config& c, OdometryParams& o) {
  o.ticks_per_revolution = c.get<int>("ticks_per_revolution", o.ticks_per_revolution);
  if (o.ticks_per_revolution < 0) c.fail("ticks_per_revolution", "must be >= 0 (0: no ticks)");
  o.wheel_radius_error = pair(c, "wheel_radius_error", o.wheel_radius_error);
  if (!((o.wheel_radius_error.array().abs() < 0.5).all())) {
    c.fail("wheel_radius_error", "must be fractions in (-0.5, 0.5) (0.004 = 0.4 %)");
  }
  o.track_error = c.get<double>("track_error", o.track_error);
  if (!(std::fabs(o.track_error) < 0.5)) c.fail("track_error", "must be a fraction in (-0.5, 0.5)");
  if (auto n = c.optional_child("noise")) {
    o.k = pair(*n, "k", o.k);
    if (!(o.k.array() >= 0.0).all() || !o.k.allFinite()) n->fail("k", "must be >= 0 (sqrt(m))");
    o.correlation = correlation(*n, "correlation", o.correlation);
  }
  if (auto s = c.optional_child("slip")) {
    o.slip_probability = probability(*s, "probability", o.slip_probability);
    o.slip_turn_probability = s->get_nonnegative("turn_probability", o.slip_turn_probability);
    o.slip_mean_fraction = s->get_nonnegative("mean_fraction", o.slip_mean_fraction);
  }
}

void read_lrf(const Config& c, LrfParams& l) {
  l.fov = c.get_positive("fov_deg", l.fov / kDeg) * kDeg;
  if (l.fov > 2.0 * M_PI + 1e-9) c.fail("fov_deg", "must be at most 360 degrees");
  l.min_range = c.get_nonnegative("min_range", l.min_range);
  l.max_range = c.get_positive("max_range", l.max_range);
  if (!(l.max_range > l.min_range)) c.fail("max_range", "must be greater than min_range");
  l.known_ids = c.get<bool>("known_ids", l.known_ids);
  if (auto n = c.optional_child("noise")) {
    l.range_sigma = n->get_nonnegative("range_sigma", l.range_sigma);
    l.range_slope = n->get_nonnegative("range_slope", l.range_slope);
    l.bearing_sigma = n->get_nonnegative("bearing_sigma_deg", l.bearing_sigma / kDeg) * kDeg;
    l.correlation = correlation(*n, "correlation", l.correlation);
  }
  l.miss_probability = probability(c, "miss_probability", l.miss_probability);
  if (auto f = c.optional_child("false_detections")) {
    l.false_rate = f->get_nonnegative("rate", l.false_rate);
    if (l.false_rate > 50.0) f->fail("rate", "must be at most 50 per scan");
  }
  l.range_resolution = c.get_nonnegative("range_resolution", l.range_resolution);
  l.bearing_resolution =
      c.get_nonnegative("bearing_resolution_deg", l.bearing_resolution / kDeg) * kDeg;
}
}  // namespace

double OdometryParams::tick() const {
  return ticks_per_revolution > 0 ? 2.0 * M_PI * wheel_radius / ticks_per_revolution : 0.0;
}

void read_indoor_keys(const Config& c, SensorParams& p) {
  if (p.kind == SensorKind::odometry) read_odometry(c, p.odometry);
  if (p.kind == SensorKind::lrf) read_lrf(c, p.lrf);
}

void indoor_keys_to_yaml(const SensorParams& p, YAML::Node& n) {
  if (p.kind == SensorKind::odometry) {
    const OdometryParams& o = p.odometry;
    n["ticks_per_revolution"] = o.ticks_per_revolution;
    n["wheel_radius_error"] = yaml_list(Eigen::VectorXd(o.wheel_radius_error));
    n["track_error"] = yaml_number(o.track_error);
    n["noise"]["k"] = yaml_list(Eigen::VectorXd(o.k));
    n["noise"]["correlation"] = yaml_number(o.correlation);
    n["slip"]["probability"] = yaml_number(o.slip_probability);
    n["slip"]["turn_probability"] = yaml_number(o.slip_turn_probability);
    n["slip"]["mean_fraction"] = yaml_number(o.slip_mean_fraction);
  } else if (p.kind == SensorKind::lrf) {
    const LrfParams& l = p.lrf;
    n["fov_deg"] = yaml_number(l.fov / kDeg);
    n["min_range"] = yaml_number(l.min_range);
    n["max_range"] = yaml_number(l.max_range);
    n["known_ids"] = l.known_ids;
    n["noise"]["range_sigma"] = yaml_number(l.range_sigma);
    n["noise"]["range_slope"] = yaml_number(l.range_slope);
    n["noise"]["bearing_sigma_deg"] = yaml_number(l.bearing_sigma / kDeg);
    n["noise"]["correlation"] = yaml_number(l.correlation);
    n["miss_probability"] = yaml_number(l.miss_probability);
    n["false_detections"]["rate"] = yaml_number(l.false_rate);
    n["range_resolution"] = yaml_number(l.range_resolution);
    n["bearing_resolution_deg"] = yaml_number(l.bearing_resolution / kDeg);
  }
}

}  // namespace kfloc::scenario

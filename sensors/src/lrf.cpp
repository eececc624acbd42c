#include "kfloc/sensors/lrf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kfloc/common/angles.hpp"
#include "kfloc/sensors/quantize.hpp"

namespace kfloc::sensors {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Observation {
  int id = -1;                            // published id
  Eigen::Vector2d clean{kNaN, kNaN};      // NaN for a false detection
  Eigen::Vector2d measured = Eigen::Vector2d::Zero();
  Eigen::Vector2d gaussian = Eigen::Vector2d::Zero();
};
}  // namespace

std::vector<LandmarkSighting> visible_landmarks(const scenario::FloorPlan& plan, const scenario::LrfParams& lrf,
                                                const scenario::Vec2& p, double heading) {
  std::vector<LandmarkSighting> out;
  for (const auto& l : plan.landmarks) {
    const scenario::Vec2 to = l.position - p;
    const double d = to.norm();
    if (d < lrf.min_range || d > lrf.max_range) continue;
    const double b = wrap_angle(std::atan2(to.y(), to.x()) - heading);
    if (std::fabs(b) > 0.5 * lrf.fov) continue;
    if (!plan.line_of_sight(p, l.position)) continue;
    out.push_back({l.id, d, b});
  }
  return out;
}

Eigen::Matrix2d observation_covariance(const scenario::LrfParams& lrf, double d) {
  const double sr = lrf.range_sigma_at(d), sb = lrf.bearing_sigma;
  Eigen::Matrix2d c;
  c << sr * sr, lrf.correlation * sr * sb, lrf.correlation * sr * sb, sb * sb;
  return c;
}

LrfSource::LrfSource(const scenario::SensorParams& p, const scenario::FloorPlan& plan, std::uint64_t seed)
    : lrf_(p.lrf),
      plan_(plan),
      dropout_probability_(p.dropout_probability),
      gaussian_rng_(make_rng(seed, p.name + "/gaussian")),
      miss_rng_(make_rng(seed, p.name + "/miss")),
      false_rng_(make_rng(seed, p.name + "/false")),
      dropout_rng_(make_rng(seed, p.name + "/dropout")) {}

void LrfSource::measure(double /*t*/, const std::optional<scenario::TruthState>& state,
                        Measurement& m) {
  std::vector<Observation> scan;
  if (state) {
    const scenario::Vec2 p = state->position.head<2>();
    for (const auto& s : visible_landmarks(plan_, lrf_, p, state->attitude.z())) {
      const double sr = lrf_.range_sigma_at(s.range), sb = lrf_.bearing_sigma;
      const double rho = lrf_.correlation;
      const double z1 = standard_normal(gaussian_rng_), z2 = standard_normal(gaussian_rng_);
      const bool missed = uniform01(miss_rng_) < lrf_.miss_probability;
      if (missed) continue;
      Observation o;
      o.id = lrf_.known_ids ? s.id : -1;
      o.clean = {s.range, s.bearing};
      // Cholesky factor of observation_covariance(): [[sr, 0], [rho sb, sb sqrt(1 - rho^2)]]
      o.gaussian = {sr * z1, sb * (rho * z1 + std::sqrt(1.0 - rho * rho) * z2)};
      scan.push_back(o);
    }
    const int clutter = lrf_.false_rate > 0.0 ? poisson(false_rng_, lrf_.false_rate) : 0;
    for (int k = 0; k < clutter; ++k) {
      Observation o;  // id -1 and no clean value, also when the ids are known
      const double b = (uniform01(false_rng_) - 0.5) * lrf_.fov;
      const double r = lrf_.min_range + (lrf_.max_range - lrf_.min_range) * uniform01(false_rng_);
      o.measured = {r, b};
      scan.push_back(o);
    }
  }
  const bool dropped = uniform01(dropout_rng_) < dropout_probability_;

  for (auto& o : scan) {
    if (std::isnan(o.clean.x())) continue;  // false detection: measured already set
    const Eigen::Vector2d z = o.clean + o.gaussian;
    o.measured.x() = std::max(quantize(z.x(), lrf_.range_resolution), 0.0);
    o.measured.y() = wrap_angle(quantize(z.y(), lrf_.bearing_resolution));
  }
  std::stable_sort(scan.begin(), scan.end(), [](const Observation& a, const Observation& b) {
    return a.measured.y() < b.measured.y();
  });

  const auto n = static_cast<Eigen::Index>(2 * scan.size());
  m.clean.resize(n);
  m.noise = NoiseDraw{};
  m.noise.measured.resize(n);
  m.noise.error.resize(n);
  m.noise.gaussian.resize(n);
  m.noise.correlated = Eigen::VectorXd::Zero(n);
  m.noise.bias = Eigen::VectorXd::Zero(n);
  m.landmark_ids.clear();
  for (size_t i = 0; i < scan.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(2 * i);
    const Observation& o = scan[i];
    m.landmark_ids.push_back(o.id);
    m.clean.segment<2>(k) = o.clean;
    m.noise.measured.segment<2>(k) = o.measured;
    m.noise.gaussian.segment<2>(k) = o.gaussian;
    m.noise.error[k] = o.measured.x() - o.clean.x();  // NaN for a false detection
    m.noise.error[k + 1] = wrap_angle(o.measured.y() - o.clean.y());
    if (std::isnan(o.clean.x())) m.noise.outlier = true;
  }
  m.noise.dropped = dropped;
}

}  // namespace kfloc::sensors

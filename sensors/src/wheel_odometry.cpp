#include "kfloc/sensors/wheel_odometry.hpp"

#include <algorithm>
#include <cmath>

namespace kfloc::sensors {

Eigen::Vector2d wheel_speeds(const scenario::TruthState& s, double track) {
  const double v = s.velocity_body.x(), omega = s.angular_rate.z();
  return {v - 0.5 * omega * track, v + 0.5 * omega * track};
}

WheelOdometrySource::WheelOdometrySource(const scenario::SensorParams& p, std::uint64_t seed)
    : odo_(p.odometry),
      track_true_(p.odometry.track * (1.0 + p.odometry.track_error)),
      dropout_probability_(p.dropout_probability),
      gaussian_rng_(make_rng(seed, p.name + "/gaussian")),
      slip_rng_(make_rng(seed, p.name + "/slip")),
      dropout_rng_(make_rng(seed, p.name + "/dropout")) {}

void WheelOdometrySource::on_truth(const scenario::TruthState& truth) {
  Knot k;
  k.t = to_seconds(truth.utime);
  k.speed = wheel_speeds(truth, track_true_);
  if (have_truth_) {
    k.travel = last_.travel + last_.speed * (k.t - last_.t);
    previous_ = last_;
  } else {
    previous_ = k;
    have_truth_ = true;
  }
  last_ = k;
}

Eigen::Vector2d WheelOdometrySource::ground_travel(double t) const {
  const Knot& k = t >= last_.t ? last_ : previous_;
  return k.travel + k.speed * std::max(t - k.t, 0.0);
}

Eigen::Vector2d WheelOdometrySource::encoder_ticks() const {
  const double tick = odo_.tick();
  if (tick <= 0.0) return rolled_;  // no quantisation: the exact rolled distance, m
  return (rolled_.array() / tick).floor().matrix();
}

void WheelOdometrySource::measure(double t, const std::optional<scenario::TruthState>& state,
                                  Measurement& m) {
  const Eigen::Vector2d ground = have_truth_ ? ground_travel(t) : ground_instant_;
  const Eigen::Vector2d d = ground - ground_instant_;  // this instant's interval
  const double dt = t - t_instant_;
  const double omega = dt > 0.0 ? (d.y() - d.x()) / (track_true_ * dt) : 0.0;

  // Every stream draws the same number of values per instant, whatever happens.
  const double z1 = standard_normal(gaussian_rng_), z2 = standard_normal(gaussian_rng_);
  const double s_l = odo_.k.x() * std::sqrt(std::fabs(d.x()));
  const double s_r = odo_.k.y() * std::sqrt(std::fabs(d.y()));
  const double rho = odo_.correlation;
  const Eigen::Vector2d n(s_l * z1, s_r * (rho * z1 + std::sqrt(1.0 - rho * rho) * z2));

  const double u = uniform01(slip_rng_);
  const double f_l = exponential(slip_rng_, odo_.slip_mean_fraction);
  const double f_r = exponential(slip_rng_, odo_.slip_mean_fraction);
  const double p_slip =
      std::min(1.0, odo_.slip_probability + odo_.slip_turn_probability * std::fabs(omega));
  const bool slip = u < p_slip && d.cwiseAbs().maxCoeff() > 0.0;
  const Eigen::Vector2d slip_part = slip ? Eigen::Vector2d(f_l * d.x(), f_r * d.y())
                                         : Eigen::Vector2d::Zero();
  const bool dropped = uniform01(dropout_rng_) < dropout_probability_;

  const Eigen::Vector2d scale_part =
      (d.array() / (1.0 + odo_.wheel_radius_error.array())).matrix() - d;
  rolled_ += d + scale_part + n + slip_part;
  gaussian_sum_ += n;
  bias_sum_ += scale_part;
  slipped_ = slipped_ || slip;
  t_instant_ = t;
  ground_instant_ = ground;

  const double tick = odo_.tick();
  const Eigen::Vector2d ticks = encoder_ticks();
  const Eigen::Vector2d measured =
      tick > 0.0 ? Eigen::Vector2d((ticks - ticks_published_) * tick) : Eigen::Vector2d(ticks - ticks_published_);
  m.clean = ground - ground_published_;
  m.interval = t - t_published_;
  m.noise = NoiseDraw{};
  m.noise.measured = measured;
  m.noise.error = measured - m.clean;
  m.noise.gaussian = gaussian_sum_;
  m.noise.correlated = Eigen::VectorXd::Zero(2);
  m.noise.bias = bias_sum_;
  m.noise.outlier = slipped_;
  m.noise.dropped = dropped;
  if (!dropped && state) {  // it will be published: the next message starts here
    t_published_ = t;
    ground_published_ = ground;
    ticks_published_ = ticks;
    gaussian_sum_.setZero();
    bias_sum_.setZero();
    slipped_ = false;
  }
}

}  // namespace kfloc::sensors

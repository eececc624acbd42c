#pragma once
// Wheel odometry of the differential-drive robot. The true ground speed of each wheel
// follows from the truth, v_l,r = v -+ omega b_true / 2 with the TRUE track
// b_true = track (1 + track_error), held over each truth step (the rule of propagate()),
// so the ground travel d_w between two instants is exact for the simulated motion.
// Per instant interval the encoder of wheel w rolls (OdometryParams, sensor_params.hpp)
//   rolled_w = d_w / (1 + e_w)        radius error: a bigger wheel turns less
//            + n_w                    n ~ N(0, Sigma(d)), Sigma_ww = k_w^2 |d_w|,
//                                     Sigma_lr = rho k_l k_r sqrt(|d_l| |d_r|)
//            + slip_w                 f_w |d_w| sign(d_w), f_w ~ Exp(mean), in an interval
//                                     that slips (probability p0 + p_turn |omega|)
// and counts ticks of the ACCUMULATED rolled distance: delta = tick (N_now - N_then),
// N = floor(rolled_total / tick), so quantisation does not accumulate. A message covers
// the time since the previous PUBLISHED one (a dropped sample lengthens the next).
//
// Noise annotation per wheel: clean = ground travel d, measured = encoder delta,
// gaussian = sum of n, bias = sum of the radius-error part, correlated = 0,
// outlier = a slip happened in the interval; error - gaussian - bias = slip + ticks.

#include <optional>

#include "kfloc/sensors/measurement_source.hpp"
#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

// The wheel speeds (left, right) of a truth state for the track b: v -+ omega b / 2.
Eigen::Vector2d wheel_speeds(const scenario::TruthState& s, double track);

class WheelOdometrySource : public MeasurementSource {
 public:
  WheelOdometrySource(const scenario::SensorParams& params, std::uint64_t scenario_seed);

  void on_truth(const scenario::TruthState& truth) override;
  void measure(double t, const std::optional<scenario::TruthState>& state, Measurement& m) override;

  // True ground travel of (left, right) since the first truth sample, at t (s), for t
  // not before the second-to-last truth sample.
  Eigen::Vector2d ground_travel(double t) const;
  double true_track() const { return track_true_; }

 private:
  struct Knot {
    double t = 0.0;
    Eigen::Vector2d travel = Eigen::Vector2d::Zero();
    Eigen::Vector2d speed = Eigen::Vector2d::Zero();
  };
  Eigen::Vector2d encoder_ticks() const;

  scenario::OdometryParams odo_;
  double track_true_;
  double dropout_probability_;
  Rng gaussian_rng_, slip_rng_, dropout_rng_;
  bool have_truth_ = false;
  Knot previous_, last_;

  double t_instant_ = 0.0;                      // previous instant
  Eigen::Vector2d ground_instant_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d rolled_ = Eigen::Vector2d::Zero();  // accumulated encoder distance, m
  // Since the last published message:
  double t_published_ = 0.0;
  Eigen::Vector2d ground_published_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d ticks_published_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d gaussian_sum_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d bias_sum_ = Eigen::Vector2d::Zero();
  bool slipped_ = false;
};

}  // namespace kfloc::sensors

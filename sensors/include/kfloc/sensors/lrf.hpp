#pragma once
// Laser range finder observing the point landmarks of the floor plan. At a scan instant
// with the robot at p, heading theta, landmark L is VISIBLE when
//   d = |L - p| in [min_range, max_range],
//   bearing b = wrap(atan2(L - p) - theta) with |b| <= fov / 2, and
//   no wall touches the segment p -> L (FloorPlan::line_of_sight).
// Each visible landmark is missed with miss_probability, else observed as
//   [r, b] + L_d z,  L_d L_d^T = [[s_r^2, rho s_r s_b], [rho s_r s_b, s_b^2]],
//   s_r = range_sigma + range_slope d,  s_b = bearing_sigma,  z ~ N(0, I2),
// then quantised (range_resolution, bearing_resolution), r >= 0, b wrapped. Each scan also
// holds Poisson(false_rate) false detections (clutter), uniform in bearing over the field
// of view and in range over [min_range, max_range], id -1. Observations come in scan
// order (bearing ascending, right to left); ids are the landmarks' when known_ids, else -1.
// Streams: gaussian (2 per visible landmark), miss (1 per visible landmark), false
// (the count, then 2 per false detection), dropout (1 per scan).

#include <vector>

#include "kfloc/scenario/floor_plan.hpp"
#include "kfloc/sensors/measurement_source.hpp"
#include "kfloc/sensors/random.hpp"

namespace kfloc::sensors {

struct LandmarkSighting {
  int id = 0;
  double range = 0.0;    // m
  double bearing = 0.0;  // rad, CCW from the forward axis, (-pi, pi]
};

// The landmarks the LRF can see from (position, heading), in landmark order.
std::vector<LandmarkSighting> visible_landmarks(const scenario::FloorPlan& plan, const scenario::LrfParams& lrf,
                                                const scenario::Vec2& position, double heading);

// Covariance of one observation (range, bearing) of a landmark at distance d.
Eigen::Matrix2d observation_covariance(const scenario::LrfParams& lrf, double d);

class LrfSource : public MeasurementSource {
 public:
  LrfSource(const scenario::SensorParams& params, const scenario::FloorPlan& plan, std::uint64_t scenario_seed);

  void measure(double t, const std::optional<scenario::TruthState>& state, Measurement& m) override;

 private:
  scenario::LrfParams lrf_;
  scenario::FloorPlan plan_;
  double dropout_probability_;
  Rng gaussian_rng_, miss_rng_, false_rng_, dropout_rng_;
};

}  // namespace kfloc::sensors

#pragma once
// Laser range finder observation of a point landmark at a known position (see docs/models.md,
// "Indoor robot"), over the state [x, y, theta] of indoor_motion.hpp. The LRF sits at the
// robot's reference point; the bearing is CCW from the robot's forward axis.
//   dx = lx - x,  dy = ly - y,  r = sqrt(dx^2 + dy^2)
//   h(x) = [r,  wrap(atan2(dy, dx) - theta)]                (M = 2, bearing an angle)
//   H    = [-dx/r     -dy/r     0;
//            dy/r^2   -dx/r^2  -1]
//   distance(x) = r: the predicted range, which a distance-adaptive MeasurementNoise scales R
//   with (sigma_r(d) = sigma_r0 + k d, keeping the range-bearing correlation of R0).
// Below kMinRange the direction is undefined: H is zero (no information rather than NaN).
#include <cmath>

#include <Eigen/Core>

#include "kfloc/filter/angles.hpp"
#include "kfloc/filter/model_base.hpp"
#include "kfloc/models/indoor_motion.hpp"

namespace kfloc::models {

class RangeBearing : public filter::MeasurementModelBase<indoor::kStateDim, 2, 1> {
 public:
  static constexpr double kMinRange = 1e-6;

  RangeBearing() = default;
  RangeBearing(int id, const Eigen::Vector2d& position) : id_(id), landmark_(position) {}

  int id() const { return id_; }
  const Eigen::Vector2d& landmark() const { return landmark_; }

  filter::Vector<M> h(const StateType& x) const {
    const double dx = landmark_.x() - x[indoor::kX];
    const double dy = landmark_.y() - x[indoor::kY];
    return filter::Vector<M>(std::hypot(dx, dy),
                             filter::wrap_angle(std::atan2(dy, dx) - x[indoor::kTheta]));
  }

  filter::Jacobian<M, N> H(const StateType& x) const {
    const double dx = landmark_.x() - x[indoor::kX];
    const double dy = landmark_.y() - x[indoor::kY];
    const double r2 = dx * dx + dy * dy;
    const double r = std::sqrt(r2);
    filter::Jacobian<M, N> J = filter::Jacobian<M, N>::Zero();
    if (r < kMinRange) return J;
    J << -dx / r, -dy / r, 0.0,
         dy / r2, -dx / r2, -1.0;
    return J;
  }

  double distance(const StateType& x) const {
    return std::hypot(landmark_.x() - x[indoor::kX], landmark_.y() - x[indoor::kY]);
  }

 private:
  int id_ = -1;
  Eigen::Vector2d landmark_ = Eigen::Vector2d::Zero();
};

}  // namespace kfloc::models

#pragma once
// Underwater measurement models over the state [n, e, d, u, v, w] (underwater_process.hpp).
//   Dvl            z = [u, v, w]  body velocity (bottom lock), M = 3, H = [0 I]
//   Depth          z = d          pressure depth, M = 1, H = [0 0 1 0 0 0]
//   RangeToBeacon  z = |p - b|    slant range to a beacon at b (NED), M = 1,
//                  H = [(p - b)' / |p - b|, 0 0 0];  distance(x) = predicted range, which a
//                  distance-adaptive MeasurementNoise scales R with.
// Noise covariances are not part of the models: pass R (e.g. from filter::MeasurementNoise).
#include <cmath>

#include <Eigen/Core>

#include "kfloc/filter/model_base.hpp"
#include "kfloc/models/underwater_process.hpp"

namespace kfloc::models {

class Dvl : public filter::MeasurementModelBase<uw::kStateDim, 3> {
 public:
  filter::Vector<M> h(const StateType& x) const { return x.tail<3>(); }
  filter::Jacobian<M, N> H(const StateType& /*x*/) const {
    filter::Jacobian<M, N> J = filter::Jacobian<M, N>::Zero();
    J.rightCols<3>().setIdentity();
    return J;
  }
};

class Depth : public filter::MeasurementModelBase<uw::kStateDim, 1> {
 public:
  filter::Vector<M> h(const StateType& x) const { return filter::Vector<M>(x[uw::kD]); }
  filter::Jacobian<M, N> H(const StateType& /*x*/) const {
    filter::Jacobian<M, N> J = filter::Jacobian<M, N>::Zero();
    J(0, uw::kD) = 1.0;
    return J;
  }
};

class RangeToBeacon : public filter::MeasurementModelBase<uw::kStateDim, 1> {
 public:
  // Below this range (m) the direction to the beacon is undefined and H is set to zero: the
  // measurement then carries no positional information.
  static constexpr double kMinRange = 1e-6;

  explicit RangeToBeacon(const Eigen::Vector3d& beacon = Eigen::Vector3d::Zero())
      : beacon_(beacon) {}

  const Eigen::Vector3d& beacon() const { return beacon_; }

  filter::Vector<M> h(const StateType& x) const { return filter::Vector<M>(distance(x)); }

  filter::Jacobian<M, N> H(const StateType& x) const {
    filter::Jacobian<M, N> J = filter::Jacobian<M, N>::Zero();
    const Eigen::Vector3d delta = x.head<3>() - beacon_;
    const double r = delta.norm();
    if (r > kMinRange) J.leftCols<3>() = delta.transpose() / r;
    return J;
  }

  double distance(const StateType& x) const { return (x.head<3>() - beacon_).norm(); }

 private:
  Eigen::Vector3d beacon_;
};

}  // namespace kfloc::models

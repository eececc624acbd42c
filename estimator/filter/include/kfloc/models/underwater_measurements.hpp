#pragma once
// Underwater measurement models over the state of underwater_process.hpp, N = 6
// [n, e, d, u, v, w], N = 11 (with the sensor errors [bu, bv, bw, bd, br] appended), N = 14
// (and the attitude errors, which no measurement sees directly) or N = 15 (and a second depth
// error bd2):
//   Dvl            z = [u, v, w] (+ [bu, bv, bw])   body velocity (bottom lock), M = 3,
//                  distance(x) = |v|: a speed-dependent MeasurementNoise scales R with it
//   Depth          z = d (+ bd) (+ bd2)             pressure depth, M = 1
//   RangeToBeacon  z = |p - b| (+ br)               slant range to a beacon at b (NED), M = 1,
//                  H = [(p - b)' / |p - b|, 0 ..., (1)];  distance(x) = |p - b|, which a
//                  distance-adaptive MeasurementNoise scales R with.
//   UsblFix        z = p                            USBL position fix, M = 3, H = [I 0 ...]; its
//                  R follows from the geometry seen from the transceiver T (covariance()).
// Noise covariances are not part of the models: pass R (e.g. from filter::MeasurementNoise).
#include <cmath>

#include <Eigen/Core>

#include "kfloc/filter/model_base.hpp"
#include "kfloc/models/underwater_process.hpp"

namespace kfloc::models {

namespace uw {
template <int N>
inline constexpr bool kHasSensorErrors = N >= kSensorErrorStateDim;
template <int N>
inline constexpr bool kHasSecondDepthError = N == kTwoDepthErrorStateDim;
}  // namespace uw

template <int N_>
class DvlT : public filter::MeasurementModelBase<N_, 3> {
  using Base = filter::MeasurementModelBase<N_, 3>;

 public:
  using Base::M;
  using Base::N;
  using typename Base::StateType;

  filter::Vector<M> h(const StateType& x) const {
    filter::Vector<M> z = x.template segment<3>(uw::kU);
    if constexpr (uw::kHasSensorErrors<N>) z += x.template segment<3>(uw::kBu);
    return z;
  }
  filter::Jacobian<M, N> H(const StateType& /*x*/) const {
    filter::Jacobian<M, N> J = filter::Jacobian<M, N>::Zero();
    J.template block<3, 3>(0, uw::kU).setIdentity();
    if constexpr (uw::kHasSensorErrors<N>) J.template block<3, 3>(0, uw::kBu).setIdentity();
    return J;
  }

  // The speed through the body frame: a DVL's error grows with it (data sheets give
  // sigma(V)^2 = sigma0^2 + (k V)^2, the quadratic MeasurementNoise form).
  double distance(const StateType& x) const { return x.template segment<3>(uw::kU).norm(); }
};

template <int N_>
class DepthT : public filter::MeasurementModelBase<N_, 1> {
  using Base = filter::MeasurementModelBase<N_, 1>;

 public:
  using Base::M;
  using Base::N;
  using typename Base::StateType;

  filter::Vector<M> h(const StateType& x) const {
    double z = x[uw::kD];
    if constexpr (uw::kHasSensorErrors<N>) z += x[uw::kBd];
    if constexpr (uw::kHasSecondDepthError<N>) z += x[uw::kBd2];
    return filter::Vector<M>(z);
  }
  filter::Jacobian<M, N> H(const StateType& /*x*/) const {
    filter::Jacobian<M, N> J = filter::Jacobian<M, N>::Zero();
    J(0, uw::kD) = 1.0;
    if constexpr (uw::kHasSensorErrors<N>) J(0, uw::kBd) = 1.0;
    if constexpr (uw::kHasSecondDepthError<N>) J(0, uw::kBd2) = 1.0;
    return J;
  }
};

template <int N_>
class RangeToBeaconT : public filter::MeasurementModelBase<N_, 1> {
  using Base = filter::MeasurementModelBase<N_, 1>;

 public:
  using Base::M;
  using Base::N;
  using typename Base::StateType;

  // Below this range (m) the direction to the beacon is undefined and its row of H is set to
  // zero: the measurement then carries no positional information.
  static constexpr double kMinRange = 1e-6;

  explicit RangeToBeaconT(const Eigen::Vector3d& beacon = Eigen::Vector3d::Zero())
      : beacon_(beacon) {}

  const Eigen::Vector3d& beacon() const { return beacon_; }

  filter::Vector<M> h(const StateType& x) const {
    double z = distance(x);
    if constexpr (uw::kHasSensorErrors<N>) z += x[uw::kBr];
    return filter::Vector<M>(z);
  }

  filter::Jacobian<M, N> H(const StateType& x) const {
    filter::Jacobian<M, N> J = filter::Jacobian<M, N>::Zero();
    const Eigen::Vector3d delta = x.template head<3>() - beacon_;
    const double r = delta.norm();
    if (r > kMinRange) J.template leftCols<3>() = delta.transpose() / r;
    if constexpr (uw::kHasSensorErrors<N>) J(0, uw::kBr) = 1.0;
    return J;
  }

  // The geometric range: the distance an adaptive noise grows with (not the range error).
  double distance(const StateType& x) const { return (x.template head<3>() - beacon_).norm(); }

 private:
  Eigen::Vector3d beacon_;
};

// A USBL measures the vehicle from its transceiver T as (slant range r, azimuth a, elevation
// e) with D = p - T = r [cos e cos a, cos e sin a, sin e] (e positive down) and publishes the
// position T + D. Noise Sigma on (r, a, e) is, to first order, R = J Sigma J' on the fix,
// J = dD/d(r, a, e): the range error along the line of sight, the angle errors across it,
// growing with r. R is taken at the predicted position, as the distance-adaptive range noise
// is, so that it does not depend on the measurement's own error.
template <int N_>
class UsblFixT : public filter::MeasurementModelBase<N_, 3> {
  using Base = filter::MeasurementModelBase<N_, 3>;

 public:
  using Base::M;
  using Base::N;
  using typename Base::StateType;

  // Closer than this (m) the line of sight is undefined: R is then taken along north at this
  // range, finite and positive definite (no real fix is a millimetre from its transceiver).
  static constexpr double kMinRange = 1e-3;

  explicit UsblFixT(const Eigen::Vector3d& transceiver = Eigen::Vector3d::Zero())
      : transceiver_(transceiver) {}

  const Eigen::Vector3d& transceiver() const { return transceiver_; }

  filter::Vector<M> h(const StateType& x) const { return x.template head<3>(); }
  filter::Jacobian<M, N> H(const StateType& /*x*/) const {
    filter::Jacobian<M, N> J = filter::Jacobian<M, N>::Zero();
    J.template leftCols<3>().setIdentity();
    return J;
  }

  double distance(const StateType& x) const { return (x.template head<3>() - transceiver_).norm(); }

  // R = J Sigma J' at the state's position; Sigma over (range m, azimuth rad, elevation rad).
  filter::Covariance<M> covariance(const StateType& x, const filter::Covariance<M>& sigma) const {
    Eigen::Vector3d d = x.template head<3>() - transceiver_;
    if (!(d.norm() > kMinRange)) d = Eigen::Vector3d(kMinRange, 0.0, 0.0);
    const double r = d.norm();
    const double horizontal = d.template head<2>().norm();
    const double azimuth = std::atan2(d.y(), d.x()), elevation = std::atan2(d.z(), horizontal);
    const double ca = std::cos(azimuth), sa = std::sin(azimuth);
    const double ce = std::cos(elevation), se = std::sin(elevation);
    filter::Jacobian<3, 3> J;
    J << ce * ca, -r * ce * sa, -r * se * ca,
         ce * sa, r * ce * ca, -r * se * sa,
         se, 0.0, r * ce;
    filter::Covariance<M> R = J * sigma * J.transpose();
    return 0.5 * (R + R.transpose());
  }

 private:
  Eigen::Vector3d transceiver_;
};

using Dvl = DvlT<uw::kStateDim>;
using Depth = DepthT<uw::kStateDim>;
using RangeToBeacon = RangeToBeaconT<uw::kStateDim>;

}  // namespace kfloc::models

#pragma once
// What the fusion engine reports: one record per processed measurement, and estimates
// with their full covariance. Fixed-size (at most kMaxState states, kMaxDim measurement
// components) so that reporting allocates nothing.

#include <Eigen/Core>

#include "kfloc/estimator/measurement.hpp"

namespace kfloc::estimator {

constexpr int kMaxState = 15;

enum class FuseResult : std::uint8_t {
  Fused,
  RejectedGate,     // chi-square test failed (an outlier)
  RejectedInvalid,  // invalid input: non-finite, time out of range, a kind the model does not take
  RejectedUnknownId,  // no such beacon or landmark, or no landmark it could be associated with
  RejectedNumeric,  // the filter could not use it: numeric failure (state kept)
  Input,            // an input (attitude, odometry) taken by the process model
  Initialising,     // used to initialise the filter, or waiting for enough data
  Late,             // older than the fusion horizon: dropped
  Future,           // further ahead of the estimator's now than time allows: dropped
  Duplicate,        // the same measurement (sensor, utime, seq) was taken already: dropped
};

struct UpdateRecord {
  int sensor = -1;
  SensorKind kind = SensorKind::Depth;
  int id = 0;
  Utime utime = 0;
  FuseResult result = FuseResult::Input;
  int nz = 0;
  Eigen::Matrix<double, Measurement::kMaxDim, 1> measurement =
      Eigen::Matrix<double, Measurement::kMaxDim, 1>::Zero();  // z of the update
  Eigen::Matrix<double, Measurement::kMaxDim, 1> innovation =
      Eigen::Matrix<double, Measurement::kMaxDim, 1>::Zero();
  Eigen::Matrix<double, Measurement::kMaxDim, Measurement::kMaxDim> innovation_covariance =
      Eigen::Matrix<double, Measurement::kMaxDim, Measurement::kMaxDim>::Zero();
  double nis = 0.0;
  double gate = 0.0;

  bool is_update() const {
    return result == FuseResult::Fused || result == FuseResult::RejectedGate;
  }
};

struct Estimate {
  Utime utime = 0;
  int n = 0;
  Eigen::Matrix<double, kMaxState, 1> x = Eigen::Matrix<double, kMaxState, 1>::Zero();
  Eigen::Matrix<double, kMaxState, kMaxState> P =
      Eigen::Matrix<double, kMaxState, kMaxState>::Zero();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();
  // Roll, pitch, yaw the model uses (an input or estimated states) and their covariance.
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();
  Eigen::Matrix3d attitude_covariance = Eigen::Matrix3d::Zero();

  // utime, n, x and P from a filter's belief at t (the unused tail zeroed); the position
  // and attitude fields are the model's to fill.
  template <class Filter>
  void set_belief(Utime t, const Filter& f) {
    constexpr int N = Filter::N;
    static_assert(N <= kMaxState, "raise kMaxState for this model");
    utime = t;
    n = N;
    x.setZero();
    P.setZero();
    x.template head<N>() = f.state();
    P.template topLeftCorner<N, N>() = f.covariance();
  }
};

}  // namespace kfloc::estimator

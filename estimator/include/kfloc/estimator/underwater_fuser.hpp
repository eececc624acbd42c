#pragma once
// The underwater vehicle as the fusion engine sees it (state and equations: docs/models.md).
// AHRS attitude is the process model's input (held between AHRS samples); DVL, depth and
// ranges are measurement updates, each with its noise policy and chi-square gate.
// Initialisation: trilateration from the latest range of at least three beacons (within
// `init_window`) and the latest depth, velocity from the latest DVL sample; sensor-error
// states (N = 11) start at zero with their stationary variance.
// A filter that keeps rejecting every range (it lost track) or fails numerically is reset
// and initialised again; resets() counts it.

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "kfloc/estimator/fuse_innovation.hpp"
#include "kfloc/estimator/fusion_records.hpp"
#include "kfloc/filter/gating.hpp"
#include "kfloc/filter/innovation.hpp"
#include "kfloc/filter/measurement_noise.hpp"
#include "kfloc/models/trilateration.hpp"
#include "kfloc/models/underwater_measurements.hpp"
#include "kfloc/models/underwater_process.hpp"

namespace kfloc::estimator {

// N: the state dimension of models::UnderwaterProcessT (6, or 11 with sensor errors).
template <int N>
struct UnderwaterParamsT {
  static constexpr int kMaxBeacons = 8;
  models::UnderwaterProcessT<N> process;
  filter::MeasurementNoise<3> dvl_noise = filter::MeasurementNoise<3>::fixed(
      filter::Covariance<3>::Identity() * 0.01);
  filter::MeasurementNoise<1> depth_noise =
      filter::MeasurementNoise<1>::fixed(filter::Covariance<1>::Identity() * 0.04);
  double gate_probability = 0.999;
  // Beacons by sensor index: model and noise of each range sensor.
  struct Beacon {
    int sensor = -1;
    int id = 0;
    models::RangeToBeaconT<N> model;
    filter::MeasurementNoise<1> noise =
        filter::MeasurementNoise<1>::fixed(filter::Covariance<1>::Identity() * 0.01);
  };
  std::vector<Beacon> beacons;
  double max_predict_step = 0.05;   // s: longer predictions are split into steps
  double max_predict_gap = 60.0;    // s: a longer gap without data re-initialises instead
  Utime init_window = 1000000;      // us: ranges older than this are not used to initialise
  double init_velocity_sigma = 0.5; // m/s, when no DVL sample is at hand
  double init_position_sigma_floor = 0.2;  // m, added to the trilateration covariance
  int max_consecutive_range_rejections = 40;  // then the filter is reset
  // A velocity that the DVL contradicts this many times in a row is wrong, not the DVL (at
  // 5 Hz and 0.5 % outliers, five in a row by chance is a 3e-12 event): the filter is reset
  // and re-initialises with the DVL's latest sample. The case it exists for: an outlier as
  // the first DVL sample after initialisation, which the broad initial velocity prior
  // cannot reject, pins the velocity, and every good sample after it is gated out.
  int max_consecutive_dvl_rejections = 5;
};
using UnderwaterParams = UnderwaterParamsT<models::uw::kStateDim>;

template <class Filter>
class UnderwaterFuser {
 public:
  using Process = typename Filter::ProcessModel;
  static constexpr int N = Process::N;
  using Params = UnderwaterParamsT<N>;

  UnderwaterFuser(Filter prototype, Params params)
      : prototype_(prototype),
        filter_(prototype),
        params_(std::move(params)),
        dvl_gate_(params_.gate_probability),
        scalar_gate_(params_.gate_probability) {
    latest_range_.fill(Sample{});
  }

  // A recent sample of a sensor, kept for initialisation.
  struct Sample {
    Utime utime = 0;
    bool valid = false;
    std::array<double, 3> z{};
  };

  static const char* frame() { return "ned"; }

  static std::vector<std::string> state_names() {
    std::vector<std::string> names = {"n", "e", "d", "u", "v", "w"};
    if constexpr (Process::kHasSensorErrors) {
      names.insert(names.end(), {"dvl_error_u", "dvl_error_v", "dvl_error_w", "depth_error",
                                 "range_error"});
    }
    if constexpr (Process::kHasAttitudeErrors) {
      names.insert(names.end(), {"roll_error", "pitch_error", "yaw_error"});
    }
    return names;
  }

  bool initialized() const { return initialized_; }
  Utime time() const { return time_; }
  std::int64_t resets() const { return resets_; }
  const Filter& filter() const { return filter_; }

  // Everything apply() changes, for the engine's rewinds: fixed size, copied without
  // allocating.
  struct Snapshot {
    Filter filter;
    models::Attitude input;
    bool have_attitude = false, initialized = false;
    Utime time = 0;
    std::int64_t resets = 0;
    int consecutive_range_rejections = 0, consecutive_dvl_rejections = 0;
    Sample latest_dvl, latest_depth;
    std::array<Sample, Params::kMaxBeacons> latest_range;
  };
  void save(Snapshot& s) const {
    s.filter = filter_;
    s.input = input_;
    s.have_attitude = have_attitude_;
    s.initialized = initialized_;
    s.time = time_;
    s.resets = resets_;
    s.consecutive_range_rejections = consecutive_range_rejections_;
    s.consecutive_dvl_rejections = consecutive_dvl_rejections_;
    s.latest_dvl = latest_dvl_;
    s.latest_depth = latest_depth_;
    s.latest_range = latest_range_;
  }
  void restore(const Snapshot& s) {
    filter_ = s.filter;
    input_ = s.input;
    have_attitude_ = s.have_attitude;
    initialized_ = s.initialized;
    time_ = s.time;
    resets_ = s.resets;
    consecutive_range_rejections_ = s.consecutive_range_rejections;
    consecutive_dvl_rejections_ = s.consecutive_dvl_rejections;
    latest_dvl_ = s.latest_dvl;
    latest_depth_ = s.latest_depth;
    latest_range_ = s.latest_range;
  }

  void apply(const Measurement& m, UpdateRecord& out) {
    out.sensor = m.sensor;
    out.kind = m.kind;
    out.id = m.id;
    out.utime = m.utime;
    if (m.kind == SensorKind::Attitude) {
      if (initialized_) predict_to(m.utime);
      input_.roll = m.z[AttitudeZ::roll];
      input_.pitch = m.z[AttitudeZ::pitch];
      input_.yaw = m.z[AttitudeZ::yaw];
      input_.rate = Eigen::Vector3d(m.z[AttitudeZ::p], m.z[AttitudeZ::q], m.z[AttitudeZ::r]);
      have_attitude_ = true;
      out.result = FuseResult::Input;
      return;
    }
    if (!initialized_) {
      remember(m);
      out.result = FuseResult::Initialising;
      try_initialize(m.utime);
      return;
    }
    if (!predict_to(m.utime)) {
      out.result = FuseResult::RejectedNumeric;
      reset();
      return;
    }
    switch (m.kind) {
      case SensorKind::Velocity: {
        const filter::Vector<3> z(m.z[VelocityZ::u], m.z[VelocityZ::v], m.z[VelocityZ::w]);
        fuse(dvl_, z, params_.dvl_noise.covariance_for(dvl_, filter_.state()), dvl_gate_, out);
        if (out.result == FuseResult::RejectedGate) {
          if (++consecutive_dvl_rejections_ > params_.max_consecutive_dvl_rejections) {
            reset();
            remember(m);  // re-initialise with this (agreeing) sample, not the stale one
          }
        } else if (out.result == FuseResult::Fused) {
          consecutive_dvl_rejections_ = 0;
        }
        break;
      }
      case SensorKind::Depth: {
        const filter::Vector<1> z(m.z[DepthZ::depth]);
        fuse(depth_, z, params_.depth_noise.covariance_for(depth_, filter_.state()), scalar_gate_,
             out);
        break;
      }
      case SensorKind::Range: {
        const auto* beacon = beacon_for(m.sensor);
        if (beacon == nullptr) {
          out.result = FuseResult::RejectedUnknownId;
          return;
        }
        const filter::Vector<1> z(m.z[RangeZ::range]);
        fuse(beacon->model, z, beacon->noise.covariance_for(beacon->model, filter_.state()),
             scalar_gate_, out);
        if (out.result == FuseResult::RejectedGate) {
          if (++consecutive_range_rejections_ > params_.max_consecutive_range_rejections) reset();
        } else if (out.result == FuseResult::Fused) {
          consecutive_range_rejections_ = 0;
        }
        break;
      }
      default:
        out.result = FuseResult::RejectedInvalid;
    }
  }

  // The estimate at t >= time(): the filter predicted with the attitude it holds; the
  // fuser is not changed.
  bool estimate_at(Utime t, Estimate& out) const {
    if (!initialized_) return false;
    Filter copy = filter_;
    Utime at = time_;
    if (!predict(copy, at, t, input_)) return false;
    out.set_belief(t, copy);
    out.position = copy.state().template head<3>();
    out.position_covariance = copy.covariance().template topLeftCorner<3, 3>();
    // The AHRS attitude the process model holds: an input, taken as known; with the
    // attitude errors as states, the reading minus the estimated error, with its covariance.
    out.attitude = Eigen::Vector3d(input_.roll, input_.pitch, input_.yaw);
    out.attitude_covariance.setZero();
    if constexpr (Process::kHasAttitudeErrors) {
      out.attitude -= copy.state().template segment<3>(models::uw::kEr);
      out.attitude_covariance =
          copy.covariance().template block<3, 3>(models::uw::kEr, models::uw::kEr);
    }
    return true;
  }

  void reset() {
    if (initialized_) ++resets_;
    initialized_ = false;
    filter_ = prototype_;
    consecutive_range_rejections_ = 0;
    consecutive_dvl_rejections_ = 0;
  }

 private:

  const typename Params::Beacon* beacon_for(int sensor) const {
    for (const auto& b : params_.beacons) {
      if (b.sensor == sensor) return &b;
    }
    return nullptr;
  }

  template <class Meas, int M>
  void fuse(const Meas& meas, const filter::Vector<M>& z, const filter::Covariance<M>& R,
            const filter::ChiSquareGate<M>& gate, UpdateRecord& out) {
    fuse_innovation(filter_, filter_.innovate(meas, z, R, gate), out);
  }

  // Predicts `f` from time `from` to `to` with attitude `input` held, in steps of at most
  // max_predict_step. A gap longer than max_predict_gap fails (the caller re-initialises):
  // the step count stays bounded whatever time a message carries.
  bool predict(Filter& f, Utime& from, Utime to, const models::Attitude& input) const {
    if (to - from > to_utime(params_.max_predict_gap)) return false;
    const Utime max_step = to_utime(params_.max_predict_step);
    while (from < to) {
      const Utime step = std::min(max_step, to - from);
      if (f.predict(params_.process, input, to_seconds(step)) != filter::PredictStatus::Ok) {
        return false;
      }
      from += step;
    }
    return true;
  }

  bool predict_to(Utime t) { return predict(filter_, time_, t, input_); }

  void remember(const Measurement& m) {
    if (m.kind == SensorKind::Velocity) {
      latest_dvl_ = Sample{m.utime, true, {m.z[0], m.z[1], m.z[2]}};
    } else if (m.kind == SensorKind::Depth) {
      latest_depth_ = Sample{m.utime, true, {m.z[0], 0.0, 0.0}};
    } else if (m.kind == SensorKind::Range) {
      for (std::size_t i = 0; i < params_.beacons.size() && i < latest_range_.size(); ++i) {
        if (params_.beacons[i].sensor == m.sensor) latest_range_[i] = Sample{m.utime, true, {m.z[0]}};
      }
    }
  }

  void try_initialize(Utime now) {
    if (!have_attitude_ || !latest_depth_.valid) return;
    // Runs until the first fix only: the vector here is the one allocation outside set-up.
    std::vector<models::BeaconRange> ranges;
    for (std::size_t i = 0; i < params_.beacons.size() && i < latest_range_.size(); ++i) {
      const Sample& s = latest_range_[i];
      if (!s.valid || now - s.utime > params_.init_window) continue;
      ranges.push_back({params_.beacons[i].model.beacon(), s.z[0],
                        std::sqrt(params_.beacons[i].noise.covariance(s.z[0])(0, 0))});
    }
    if (ranges.size() < 3) return;
    const auto fix = models::trilaterate(ranges, latest_depth_.z[0],
                                         std::sqrt(params_.depth_noise.base()(0, 0)));
    if (!fix.ok()) return;
    filter::State<N> x0 = filter::State<N>::Zero();
    filter::Covariance<N> P0 = filter::Covariance<N>::Zero();
    x0.template head<3>() = fix.position;
    if constexpr (Process::kHasSensorErrors) {
      for (int i = 0; i < Process::kErrorTerms; ++i) {
        const double sigma = params_.process.sensor_errors().terms[static_cast<std::size_t>(i)].sigma;
        P0(models::uw::kBu + i, models::uw::kBu + i) = sigma * sigma;
      }
    }
    P0.template topLeftCorner<3, 3>() =
        fix.covariance + Eigen::Matrix3d::Identity() * (params_.init_position_sigma_floor *
                                                        params_.init_position_sigma_floor);
    if (latest_dvl_.valid && now - latest_dvl_.utime <= params_.init_window) {
      x0.template segment<3>(models::uw::kU) =
          Eigen::Vector3d(latest_dvl_.z[0], latest_dvl_.z[1], latest_dvl_.z[2]);
      // At the measured speed: a speed-dependent DVL noise is larger than its base.
      P0.template block<3, 3>(models::uw::kU, models::uw::kU) = params_.dvl_noise.covariance(
          Eigen::Vector3d(latest_dvl_.z[0], latest_dvl_.z[1], latest_dvl_.z[2]).norm());
    } else {
      P0.template block<3, 3>(models::uw::kU, models::uw::kU) =
          Eigen::Matrix3d::Identity() * (params_.init_velocity_sigma * params_.init_velocity_sigma);
    }
    if (filter_.initialize(x0, P0)) {
      initialized_ = true;
      time_ = now;
    }
  }

  Filter prototype_;
  Filter filter_;
  Params params_;
  models::DvlT<N> dvl_;
  models::DepthT<N> depth_;
  filter::ChiSquareGate<3> dvl_gate_;
  filter::ChiSquareGate<1> scalar_gate_;
  models::Attitude input_;
  bool have_attitude_ = false;
  bool initialized_ = false;
  Utime time_ = 0;
  std::int64_t resets_ = 0;
  int consecutive_range_rejections_ = 0;
  int consecutive_dvl_rejections_ = 0;
  Sample latest_dvl_, latest_depth_;
  std::array<Sample, Params::kMaxBeacons> latest_range_;
};

}  // namespace kfloc::estimator

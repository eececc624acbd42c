#pragma once
// The underwater vehicle as the fusion engine sees it (state and equations: docs/models.md).
// AHRS attitude is the process model's input (held between AHRS samples); DVL, depth,
// ranges and USBL fixes are measurement updates, each with its noise policy and chi-square
// gate. Initialisation: trilateration from the latest range of at least three beacons (within
// `init_window`) and the latest depth, or else the latest USBL fix; velocity from the latest
// DVL sample; sensor-error states (N = 11) start at zero with their stationary variance.
// A filter that keeps rejecting every range (it lost track) or fails numerically is reset
// and initialised again; resets() counts it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "kfloc/estimator/fuse_innovation.hpp"
#include "kfloc/estimator/fusion_records.hpp"
#include "kfloc/filter/gating.hpp"
#include "kfloc/filter/innovation.hpp"
#include "kfloc/filter/measurement_noise.hpp"
#include "kfloc/models/rotation_cache.hpp"
#include "kfloc/models/trilateration.hpp"
#include "kfloc/models/underwater_measurements.hpp"
#include "kfloc/models/underwater_process.hpp"

namespace kfloc::estimator {

// What the underwater sensors' entries configure, each kind's keys read into it by its row
// of the table of kinds (estimator/src/kinds/<name>.cpp). Independent of the state
// dimension, so that the kinds read it without knowing the filter.
struct UnderwaterSensorSettings {
  static constexpr int kMaxBeacons = 8;
  filter::MeasurementNoise<3> dvl_noise = filter::MeasurementNoise<3>::fixed(
      filter::Covariance<3>::Identity() * 0.01);
  filter::MeasurementNoise<1> depth_noise =
      filter::MeasurementNoise<1>::fixed(filter::Covariance<1>::Identity() * 0.04);
  // Beacons by sensor index: position and noise of each range sensor.
  struct Beacon {
    int sensor = -1;
    int id = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    filter::MeasurementNoise<1> noise =
        filter::MeasurementNoise<1>::fixed(filter::Covariance<1>::Identity() * 0.01);
  };
  std::vector<Beacon> beacons;
  // USBL: Sigma over (slant range m, azimuth rad, elevation rad); R on the fix follows from
  // the geometry (models::UsblFixT::covariance).
  filter::Covariance<3> usbl_noise = filter::Covariance<3>(
      Eigen::Vector3d(0.01, 1e-4, 1e-4).asDiagonal());
};

// N: the state dimension of models::UnderwaterProcessT (6, or 11 with sensor errors).
template <int N>
struct UnderwaterParamsT : UnderwaterSensorSettings {
  models::UnderwaterProcessT<N> process;
  double gate_probability = 0.999;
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
  // The same for USBL fixes (1 Hz, 1-2 % outliers): a filter that refuses this many in a row
  // has lost track (without beacons nothing else would bring it back); it is reset and
  // re-initialises from the fix.
  int max_consecutive_usbl_rejections = 5;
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
        gate3_(params_.gate_probability),
        scalar_gate_(params_.gate_probability) {
    latest_range_.fill(Sample{});
  }

  // A recent sample of a sensor, kept for initialisation.
  struct Sample {
    Utime utime = 0;
    bool valid = false;
    std::array<double, 3> z{};
    std::array<double, 3> anchor{};  // USBL: the transceiver the fix was measured from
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
  // allocating; of the filter only its belief (x, P, ...), not its fixed options.
  struct Snapshot {
    typename Filter::Saved filter;
    models::Attitude input;
    bool have_attitude = false, initialized = false;
    Utime time = 0;
    std::int64_t resets = 0;
    int consecutive_range_rejections = 0, consecutive_dvl_rejections = 0;
    int consecutive_usbl_rejections = 0;
    // The initialisation's samples (a third of the snapshot) change only while the filter is
    // not initialised: a slot of the engine's history copies them only when its version is
    // not the fuser's. A version number is never given to two different sets of samples.
    std::uint64_t samples_version = std::numeric_limits<std::uint64_t>::max();  // none
    Sample latest_dvl, latest_depth, latest_usbl, previous_usbl;
    std::array<Sample, Params::kMaxBeacons> latest_range;
  };
  void save(Snapshot& s) const {
    filter_.save(s.filter);
    s.input = input_;
    s.have_attitude = have_attitude_;
    s.initialized = initialized_;
    s.time = time_;
    s.resets = resets_;
    s.consecutive_range_rejections = consecutive_range_rejections_;
    s.consecutive_dvl_rejections = consecutive_dvl_rejections_;
    s.consecutive_usbl_rejections = consecutive_usbl_rejections_;
    if (s.samples_version != samples_version_) {
      s.samples_version = samples_version_;
      s.latest_dvl = latest_dvl_;
      s.latest_depth = latest_depth_;
      s.latest_usbl = latest_usbl_;
      s.previous_usbl = previous_usbl_;
      s.latest_range = latest_range_;
    }
  }
  void restore(const Snapshot& s) {
    filter_.restore(s.filter);
    input_ = s.input;
    have_attitude_ = s.have_attitude;
    initialized_ = s.initialized;
    time_ = s.time;
    resets_ = s.resets;
    consecutive_range_rejections_ = s.consecutive_range_rejections;
    consecutive_dvl_rejections_ = s.consecutive_dvl_rejections;
    consecutive_usbl_rejections_ = s.consecutive_usbl_rejections;
    if (samples_version_ != s.samples_version) {
      samples_version_ = s.samples_version;
      latest_dvl_ = s.latest_dvl;
      latest_depth_ = s.latest_depth;
      latest_usbl_ = s.latest_usbl;
      previous_usbl_ = s.previous_usbl;
      latest_range_ = s.latest_range;
    }
  }

  void apply(const Measurement& m, UpdateRecord& out) {
    out.sensor = m.sensor;
    out.kind = m.kind;
    out.id = m.id;
    out.utime = m.utime;
    if (m.kind == SensorKind::Attitude) {
      if (initialized_) predict_to(m.utime);
      const double roll = m.z[AttitudeZ::roll], pitch = m.z[AttitudeZ::pitch],
                   yaw = m.z[AttitudeZ::yaw];
      input_.set(roll, pitch, yaw, rotations_.of(roll, pitch, yaw));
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
        fuse(dvl_, z, params_.dvl_noise.covariance_for(dvl_, filter_.state()), gate3_, out);
        // Re-initialise with this (agreeing) sample, not the stale one.
        count_refusals(out, consecutive_dvl_rejections_, params_.max_consecutive_dvl_rejections, &m);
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
        const models::RangeToBeaconT<N> model(beacon->position);
        const filter::Vector<1> z(m.z[RangeZ::range]);
        fuse(model, z, beacon->noise.covariance_for(model, filter_.state()), scalar_gate_, out);
        count_refusals(out, consecutive_range_rejections_,
                       params_.max_consecutive_range_rejections, nullptr);
        break;
      }
      case SensorKind::Usbl: {
        const models::UsblFixT<N> fix(Eigen::Vector3d(m.z[UsblZ::transceiver_n],
                                                      m.z[UsblZ::transceiver_e],
                                                      m.z[UsblZ::transceiver_d]));
        const filter::Vector<3> z(m.z[UsblZ::n], m.z[UsblZ::e], m.z[UsblZ::d]);
        fuse(fix, z, fix.covariance(filter_.state(), params_.usbl_noise), gate3_, out);
        count_refusals(out, consecutive_usbl_rejections_, params_.max_consecutive_usbl_rejections, &m);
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
    if (t <= time_) {  // nothing to predict (the estimate after an update): no copy either
      describe(t, filter_, out);
      return true;
    }
    Filter copy = filter_;
    Utime at = time_;
    if (!predict(copy, at, t, input_)) return false;
    describe(t, copy, out);
    return true;
  }

  void reset() {
    if (initialized_) ++resets_;
    initialized_ = false;
    filter_ = prototype_;
    consecutive_range_rejections_ = 0;
    consecutive_dvl_rejections_ = 0;
    consecutive_usbl_rejections_ = 0;
  }

 private:
  // One sensor's run of gate refusals: more than `limit` in a row and the filter, not the
  // sensor, is wrong: it is reset, and re-initialises from `reinitialise_from` when given
  // (else from whatever the initialisation gathers next). A fused sample ends the run.
  void count_refusals(const UpdateRecord& out, int& run, int limit,
                      const Measurement* reinitialise_from) {
    if (out.result == FuseResult::RejectedGate) {
      if (++run > limit) {
        reset();
        if (reinitialise_from != nullptr) remember(*reinitialise_from);
      }
    } else if (out.result == FuseResult::Fused) {
      run = 0;
    }
  }

  // The estimate of filter f at t.
  void describe(Utime t, const Filter& f, Estimate& out) const {
    out.set_belief(t, f);
    out.position = f.state().template head<3>();
    out.position_covariance = f.covariance().template topLeftCorner<3, 3>();
    // The AHRS attitude the process model holds: an input, taken as known; with the
    // attitude errors as states, the reading minus the estimated error, with its covariance.
    out.attitude = Eigen::Vector3d(input_.roll, input_.pitch, input_.yaw);
    out.attitude_covariance.setZero();
    if constexpr (Process::kHasAttitudeErrors) {
      out.attitude -= f.state().template segment<3>(models::uw::kEr);
      out.attitude_covariance =
          f.covariance().template block<3, 3>(models::uw::kEr, models::uw::kEr);
    }
  }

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
    samples_version_ = ++samples_versions_;  // a new number: not restored by a rewind
    if (m.kind == SensorKind::Velocity) {
      latest_dvl_ = Sample{m.utime, true, {m.z[0], m.z[1], m.z[2]}};
    } else if (m.kind == SensorKind::Depth) {
      latest_depth_ = Sample{m.utime, true, {m.z[0], 0.0, 0.0}};
    } else if (m.kind == SensorKind::Range) {
      for (std::size_t i = 0; i < params_.beacons.size() && i < latest_range_.size(); ++i) {
        if (params_.beacons[i].sensor == m.sensor) latest_range_[i] = Sample{m.utime, true, {m.z[0]}};
      }
    } else if (m.kind == SensorKind::Usbl) {
      previous_usbl_ = latest_usbl_;
      latest_usbl_ = Sample{m.utime, true, {m.z[UsblZ::n], m.z[UsblZ::e], m.z[UsblZ::d]},
                            {m.z[UsblZ::transceiver_n], m.z[UsblZ::transceiver_e],
                             m.z[UsblZ::transceiver_d]}};
    }
  }

  // The initial position: trilaterated from three or more recent ranges and the depth, or
  // else the latest USBL fix with its R once the fix before it agrees. False while neither
  // is at hand.
  bool initial_position(Utime now, Eigen::Vector3d& position, Eigen::Matrix3d& covariance) const {
    // Runs until the first fix only: the vector here is the one allocation outside set-up.
    std::vector<models::BeaconRange> ranges;
    for (std::size_t i = 0; i < params_.beacons.size() && i < latest_range_.size(); ++i) {
      const Sample& s = latest_range_[i];
      if (!s.valid || now - s.utime > params_.init_window) continue;
      ranges.push_back({params_.beacons[i].position, s.z[0],
                        std::sqrt(params_.beacons[i].noise.covariance(s.z[0])(0, 0))});
    }
    if (ranges.size() >= 3) {
      const auto fix = models::trilaterate(ranges, latest_depth_.z[0],
                                           std::sqrt(params_.depth_noise.base()(0, 0)));
      if (fix.ok()) {
        position = fix.position;
        covariance = fix.covariance;
        return true;
      }
    }
    if (!latest_usbl_.valid || !previous_usbl_.valid ||
        now - latest_usbl_.utime > params_.init_window) {
      return false;
    }
    Eigen::Vector3d previous;
    Eigen::Matrix3d previous_covariance;
    usbl_fix(latest_usbl_, position, covariance);
    usbl_fix(previous_usbl_, previous, previous_covariance);
    return usbl_fixes_agree(position, covariance, previous, previous_covariance,
                            to_seconds(latest_usbl_.utime - previous_usbl_.utime));
  }

  // A remembered USBL fix and its R (at the fix itself: there is no state yet).
  void usbl_fix(const Sample& u, Eigen::Vector3d& position, Eigen::Matrix3d& covariance) const {
    const models::UsblFixT<N> fix(Eigen::Vector3d(u.anchor[0], u.anchor[1], u.anchor[2]));
    filter::State<N> at = filter::State<N>::Zero();
    at.template head<3>() = Eigen::Vector3d(u.z[0], u.z[1], u.z[2]);
    position = at.template head<3>();
    covariance = fix.covariance(at, params_.usbl_noise);
  }

  // One fix cannot be told from an outlier (a 1-2 % wrong detection is metres off), so the
  // filter initialises from a fix only when the one before agrees with it: their difference,
  // less the displacement the latest DVL velocity gives over the interval (held attitude),
  // inside the chi-square gate of R_1 + R_2 plus the velocity's uncertainty over the interval.
  bool usbl_fixes_agree(const Eigen::Vector3d& latest, const Eigen::Matrix3d& latest_covariance,
                        const Eigen::Vector3d& previous,
                        const Eigen::Matrix3d& previous_covariance, double dt) const {
    if (!(dt > 0.0) || dt > 3.0) return false;
    Eigen::Vector3d moved = Eigen::Vector3d::Zero();
    double velocity_sigma = params_.init_velocity_sigma;
    if (latest_dvl_.valid && latest_usbl_.utime - latest_dvl_.utime <= params_.init_window) {
      const Eigen::Vector3d v(latest_dvl_.z[0], latest_dvl_.z[1], latest_dvl_.z[2]);
      moved = input_.rotation() * v * dt;
      velocity_sigma = std::sqrt(params_.dvl_noise.covariance(v.norm()).diagonal().maxCoeff());
    }
    const Eigen::Vector3d d = latest - previous - moved;
    const Eigen::Matrix3d S = latest_covariance + previous_covariance +
                              Eigen::Matrix3d::Identity() * (velocity_sigma * velocity_sigma * dt * dt);
    return gate3_.accepts(d.dot(S.ldlt().solve(d)));
  }

  void try_initialize(Utime now) {
    if (!have_attitude_ || !latest_depth_.valid) return;
    Eigen::Vector3d position;
    Eigen::Matrix3d position_covariance;
    if (!initial_position(now, position, position_covariance)) return;
    filter::State<N> x0 = filter::State<N>::Zero();
    filter::Covariance<N> P0 = filter::Covariance<N>::Zero();
    x0.template head<3>() = position;
    if constexpr (Process::kHasSensorErrors) {
      for (int i = 0; i < Process::kErrorTerms; ++i) {
        const double sigma = params_.process.sensor_errors().terms[static_cast<std::size_t>(i)].sigma;
        P0(models::uw::kBu + i, models::uw::kBu + i) = sigma * sigma;
      }
    }
    P0.template topLeftCorner<3, 3>() =
        position_covariance + Eigen::Matrix3d::Identity() * (params_.init_position_sigma_floor *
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
  filter::ChiSquareGate<3> gate3_;  // the DVL's and the USBL's (same dof, same probability)
  filter::ChiSquareGate<1> scalar_gate_;
  models::Attitude input_;
  models::RotationCache rotations_;  // of the AHRS samples, for the rewinds' second pass
  bool have_attitude_ = false;
  bool initialized_ = false;
  Utime time_ = 0;
  std::int64_t resets_ = 0;
  int consecutive_range_rejections_ = 0;
  int consecutive_dvl_rejections_ = 0;
  int consecutive_usbl_rejections_ = 0;
  Sample latest_dvl_, latest_depth_, latest_usbl_, previous_usbl_;
  std::array<Sample, Params::kMaxBeacons> latest_range_;
  std::uint64_t samples_version_ = 0;   // of the samples above
  std::uint64_t samples_versions_ = 0;  // versions given so far
};

}  // namespace kfloc::estimator

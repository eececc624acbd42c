#pragma once
// The underwater vehicle as the fusion engine sees it (state and equations: docs/models.md).
// AHRS attitude is the process model's input (held between AHRS samples); DVL, depth,
// ranges and USBL fixes are measurement updates, each kind's in its own file
// (src/kinds/<name>.cpp: its noise policy, its chi-square gate, its run of refusals), called
// through the table the list of kinds generates. Initialisation: with the attitude and a
// depth, the first position the kinds that can give one offer, in the list's order (the
// ranges: trilateration from the latest range of three or more beacons within
// `init_window` and the depth; else the USBL: the latest fix once the one before agrees);
// velocity from the latest DVL sample; sensor-error states (N = 11) start at zero with their
// stationary variance. A filter that keeps rejecting a kind's measurements (it lost track)
// or fails numerically is reset and initialised again; resets() counts it.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <optional>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "kfloc/estimator/fuse_innovation.hpp"
#include "kfloc/estimator/fusion_records.hpp"
#include "kfloc/estimator/measurement.hpp"
#include "kfloc/filter/ekf.hpp"
#include "kfloc/filter/gating.hpp"
#include "kfloc/filter/innovation.hpp"
#include "kfloc/filter/measurement_noise.hpp"
#include "kfloc/filter/ukf.hpp"
#include "kfloc/models/rotation_cache.hpp"
#include "kfloc/models/underwater_measurements.hpp"
#include "kfloc/models/underwater_process.hpp"

namespace kfloc::estimator {

// One sensor entry of the underwater estimator as its kind's update uses it, read from the
// entry by the kind's row (read_underwater_keys, src/kinds/<name>.cpp).
struct UnderwaterSensor {
  SensorKind kind = SensorKind::Attitude;
  int id = 0;                                        // a beacon's id
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // what it measures from: a beacon's position
  // Its noise policy over z (the USBL's over slant range, azimuth and elevation, from which
  // R on the fix follows by the geometry); none for the AHRS, the process model's input.
  std::variant<std::monostate, filter::MeasurementNoise<1>, filter::MeasurementNoise<3>> noise;

  template <int M>
  const filter::MeasurementNoise<M>& noise_of() const {
    return std::get<filter::MeasurementNoise<M>>(noise);
  }
};

// The underwater estimator's sensor entries by index (the order of the section's `sensors`).
// Independent of the state dimension, so that the kinds' rows read them without knowing the
// filter.
struct UnderwaterSensorSettings {
  static constexpr int kMaxBeacons = 8;
  static constexpr int kMaxSensors = 16;  // the initialisation's samples are fixed-size
  std::vector<UnderwaterSensor> sensors;

  int count(SensorKind kind) const {
    const auto of_kind = [kind](const UnderwaterSensor& s) { return s.kind == kind; };
    return static_cast<int>(std::count_if(sensors.begin(), sensors.end(), of_kind));
  }
  // The index of the first entry of `kind`, or -1.
  int first(SensorKind kind) const {
    for (std::size_t i = 0; i < sensors.size(); ++i) {
      if (sensors[i].kind == kind) return static_cast<int>(i);
    }
    return -1;
  }
  // The first entry of `kind`, or nullptr.
  const UnderwaterSensor* first_entry(SensorKind kind) const {
    const int i = first(kind);
    return i < 0 ? nullptr : &sensors[static_cast<std::size_t>(i)];
  }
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
  // s: the time constant of the low-pass on the AHRS's body rate that the turn term of Q reads
  // (0: the raw rate). See take_rate().
  double turn_rate_smoothing = 0.0;
  // Per kind: a filter that refuses this many of the kind's measurements in a row has lost
  // track and is reset (0: never). Each kind's row gives its default and its key
  // (SensorKindInfo::rejection_limit).
  std::array<int, kSensorKindCount> max_consecutive_rejections{};
};
using UnderwaterParams = UnderwaterParamsT<models::uw::kStateDim>;

template <class Filter>
class UnderwaterFuser;

// A sensor's latest sample (or the one before), kept for the initialisation: the first six
// components of its Measurement::z (the USBL's fix and transceiver).
struct UnderwaterSample {
  Utime utime = 0;
  bool valid = false;
  std::array<double, 6> z{};
};

// A DVL's body velocity (u, v, w), m/s, from the z of its Measurement or UnderwaterSample.
template <std::size_t K>
Eigen::Vector3d velocity_of(const std::array<double, K>& z) {
  return Eigen::Vector3d(z[VelocityZ::u], z[VelocityZ::v], z[VelocityZ::w]);
}

// What the initialisation has at hand when a kind that can start the filter is asked for a
// first position: every sensor's entry and its latest sample and the one before (by sensor
// index), the held attitude, and the section's initialisation settings.
struct UnderwaterStart {
  const UnderwaterSensorSettings& settings;
  const UnderwaterSample* latest;
  const UnderwaterSample* previous;
  Utime now = 0;
  Utime window = 0;             // us: samples older than this are not used
  double velocity_sigma = 0.0;  // m/s, when no DVL sample is at hand
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // body to NED, the held attitude
  const filter::ChiSquareGate<3>& gate3;

  // The latest sample of the first sensor of `kind`, or nullptr without one.
  const UnderwaterSample* latest_of(SensorKind kind) const {
    const int i = settings.first(kind);
    return i < 0 ? nullptr : &latest[i];
  }
};

// What each kind's file gives the underwater fuser, by its list entry (sensor_kind.hpp):
// with `aids` its update, called with the filter predicted to the measurement's time and the
// measurement's sensor entry, for every filter of KFLOC_UNDERWATER_UPDATE_INSTANCES; with
// `aids_starts` also a first position (and its covariance) from the samples, or false.
namespace kinds {
#define KFLOC_UNDERWATER_UPDATE_DECLARATION(row)                                               \
  template <class Filter>                                                                      \
  void row##_update(UnderwaterFuser<Filter>& fuser, const UnderwaterSensor& sensor,            \
                    const Measurement& m, UpdateRecord& out);
#define KFLOC_UNDERWATER_aids(row) KFLOC_UNDERWATER_UPDATE_DECLARATION(row)
#define KFLOC_UNDERWATER_aids_starts(row)                                                      \
  KFLOC_UNDERWATER_UPDATE_DECLARATION(row)                                                     \
  bool row##_initial_position(const UnderwaterStart& start, Eigen::Vector3d& position,         \
                              Eigen::Matrix3d& covariance);
#define KFLOC_UNDERWATER_fuser(row)
#define KFLOC_UNDERWATER_DECLARATIONS(kind, row, fusion) KFLOC_UNDERWATER_##fusion(row)
KFLOC_ESTIMATOR_SENSOR_KINDS(KFLOC_UNDERWATER_DECLARATIONS)
#undef KFLOC_UNDERWATER_DECLARATIONS
#undef KFLOC_UNDERWATER_fuser
#undef KFLOC_UNDERWATER_aids_starts
#undef KFLOC_UNDERWATER_aids
#undef KFLOC_UNDERWATER_UPDATE_DECLARATION
}  // namespace kinds

// The filters the underwater estimator builds (underwater_estimator.cpp: EKF or UKF of the
// four state dimensions); each kind's file compiles its update for these with
// KFLOC_UNDERWATER_UPDATE_INSTANCES(row).
#define KFLOC_UNDERWATER_UPDATE_INSTANCE(row, filter_type, n)                                  \
  template void row##_update<filter::filter_type<models::UnderwaterProcessT<n>>>(             \
      UnderwaterFuser<filter::filter_type<models::UnderwaterProcessT<n>>>&,                    \
      const UnderwaterSensor&, const Measurement&, UpdateRecord&);
#define KFLOC_UNDERWATER_UPDATE_INSTANCES(row)                                                 \
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ekf, models::uw::kStateDim)                            \
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ukf, models::uw::kStateDim)                            \
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ekf, models::uw::kSensorErrorStateDim)                 \
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ukf, models::uw::kSensorErrorStateDim)                 \
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ekf, models::uw::kAttitudeErrorStateDim)               \
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ukf, models::uw::kAttitudeErrorStateDim)               \
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ekf, models::uw::kTwoDepthErrorStateDim)               \
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ukf, models::uw::kTwoDepthErrorStateDim)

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
        gates_(params_.gate_probability, params_.gate_probability, params_.gate_probability,
               params_.gate_probability, params_.gate_probability, params_.gate_probability),
        dvl_sensor_(params_.first(SensorKind::Velocity)),
        depth_sensor_(params_.first(SensorKind::Depth)) {
    if (params_.sensors.size() > latest_.size()) {
      throw std::invalid_argument("more than " + std::to_string(Params::kMaxSensors) +
                                  " sensors are not supported");
    }
  }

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
    if constexpr (Process::kHasSecondDepthError) names.emplace_back("depth_error_2");
    return names;
  }

  // Whether measurements of `kind` are updates of this fuser (kinds::<row>_update).
  static bool updates(SensorKind kind) {
    return kKinds[static_cast<std::size_t>(kind)].update != nullptr;
  }
  // Whether samples of `kind` can give the filter its first position.
  static bool starts(SensorKind kind) {
    return kKinds[static_cast<std::size_t>(kind)].initial_position != nullptr;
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
    Utime time = 0, start_wait = 0, rate_time = 0;
    std::int64_t resets = 0;
    std::array<int, kSensorKindCount> rejection_runs{};
    // The initialisation's samples (2 KB, most of the snapshot) change only while the filter
    // is not initialised: a slot of the engine's history copies them only when its version
    // is not the fuser's. A version number is never given to two different sets of samples.
    std::uint64_t samples_version = std::numeric_limits<std::uint64_t>::max();  // none
    std::array<UnderwaterSample, Params::kMaxSensors> latest, previous;  // by sensor
  };
  void save(Snapshot& s) const {
    filter_.save(s.filter);
    s.input = input_;
    s.have_attitude = have_attitude_;
    s.rate_time = rate_time_;
    s.initialized = initialized_;
    s.time = time_;
    s.start_wait = start_wait_;
    s.resets = resets_;
    s.rejection_runs = rejection_runs_;
    if (s.samples_version != samples_version_) {
      s.samples_version = samples_version_;
      s.latest = latest_;
      s.previous = previous_;
    }
  }
  void restore(const Snapshot& s) {
    filter_.restore(s.filter);
    input_ = s.input;
    have_attitude_ = s.have_attitude;
    rate_time_ = s.rate_time;
    initialized_ = s.initialized;
    time_ = s.time;
    start_wait_ = s.start_wait;
    resets_ = s.resets;
    rejection_runs_ = s.rejection_runs;
    if (samples_version_ != s.samples_version) {
      samples_version_ = s.samples_version;
      latest_ = s.latest;
      previous_ = s.previous;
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
      take_rate(Eigen::Vector3d(m.z[AttitudeZ::p], m.z[AttitudeZ::q], m.z[AttitudeZ::r]),
                m.utime);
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
    // Each kind's update is in its file (src/kinds/<name>.cpp); a measurement of a sensor this
    // estimator does not have, or of a kind it does not fuse, changes nothing.
    if (m.sensor < 0 || static_cast<std::size_t>(m.sensor) >= params_.sensors.size() ||
        params_.sensors[static_cast<std::size_t>(m.sensor)].kind != m.kind) {
      out.result = FuseResult::RejectedUnknownId;
      return;
    }
    const UpdateFn update = kKinds[static_cast<std::size_t>(m.kind)].update;
    if (update == nullptr) {
      out.result = FuseResult::RejectedInvalid;
      return;
    }
    update(*this, params_.sensors[static_cast<std::size_t>(m.sensor)], m, out);
  }

  // For the kinds' updates: fuses z of `model` with noise R through the gate of its
  // dimension into the filter.
  template <class Meas>
  void fuse(const Meas& model, const filter::Vector<Meas::M>& z,
            const filter::Covariance<Meas::M>& R, UpdateRecord& out) {
    fuse_innovation(filter_, filter_.innovate(model, z, R, gate<Meas::M>()), out);
  }

  // For the kinds' updates: one kind's run of gate refusals. More than the kind's
  // max_consecutive_rejections in a row and the filter, not the sensor, is wrong: it is reset,
  // and with `reinitialise_from_it` re-initialises from `m` (an agreeing sample, not a stale
  // one), else from whatever the initialisation gathers next. A fused sample ends the run.
  void count_refusals(const UpdateRecord& out, const Measurement& m, bool reinitialise_from_it) {
    const auto kind = static_cast<std::size_t>(m.kind);
    int& run = rejection_runs_[kind];
    const int limit = params_.max_consecutive_rejections[kind];
    if (out.result == FuseResult::RejectedGate) {
      if (limit > 0 && ++run > limit) {
        reset();
        if (reinitialise_from_it) remember(m);
      }
    } else if (out.result == FuseResult::Fused) {
      run = 0;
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
    start_wait_ = kNotWaiting;
    filter_ = prototype_;
    rejection_runs_.fill(0);
  }

 private:
  using UpdateFn = void (*)(UnderwaterFuser&, const UnderwaterSensor&, const Measurement&,
                           UpdateRecord&);
  using StartFn = bool (*)(const UnderwaterStart&, Eigen::Vector3d&, Eigen::Matrix3d&);
  // What each kind's file gives this fuser: its update and its first position, or nullptr
  // for what the fuser does itself (the attitude input) or does not take (the indoor kinds).
  struct KindFusion {
    UpdateFn update;
    StartFn initial_position;
  };
  // Indexed by SensorKind, from the list; the first positions are tried in this order.
#define KFLOC_UNDERWATER_aids(row) {&kinds::row##_update<Filter>, nullptr},
#define KFLOC_UNDERWATER_aids_starts(row) \
  {&kinds::row##_update<Filter>, &kinds::row##_initial_position},
#define KFLOC_UNDERWATER_fuser(row) {nullptr, nullptr},
#define KFLOC_UNDERWATER_ENTRY(kind, row, fusion) KFLOC_UNDERWATER_##fusion(row)
  static constexpr KindFusion kKinds[] = {KFLOC_ESTIMATOR_SENSOR_KINDS(KFLOC_UNDERWATER_ENTRY)};
#undef KFLOC_UNDERWATER_ENTRY
#undef KFLOC_UNDERWATER_fuser
#undef KFLOC_UNDERWATER_aids_starts
#undef KFLOC_UNDERWATER_aids
  static_assert(std::size(kKinds) == kSensorKindCount);

  template <int M>
  const filter::ChiSquareGate<M>& gate() const {
    return std::get<M - 1>(gates_);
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

  const UnderwaterSensor& sensor(int index) const {
    return params_.sensors[static_cast<std::size_t>(index)];
  }
  const UnderwaterSample& sample(int index) const {
    return latest_[static_cast<std::size_t>(index)];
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

  // The body rate the turn term of Q reads, k^2 (|w|^2 I - w w'). The raw rate's noise would
  // count as turning: white noise of sd s on p and q adds 2 s^2 to E[|w|^2 - w_z^2], which
  // at the seed-table AHRS's 0.005 rad/s puts 5.5e-7 m^2/s^3 (k = 0.105) on the heave axis, 14
  // times its floor, while the vehicle does not pitch. A first-order low-pass of time constant
  // tau divides that variance by about 2 tau / dt (100 at tau 0.5 s and 100 Hz) and lags the
  // turns, which take seconds, by tau.
  void take_rate(const Eigen::Vector3d& measured, Utime t) {
    const double tau = params_.turn_rate_smoothing;
    if (tau <= 0.0 || !have_attitude_) {
      input_.rate = measured;
    } else if (t > rate_time_) {
      const double gain = -std::expm1(-to_seconds(t - rate_time_) / tau);
      input_.rate += gain * (measured - input_.rate);
    }
    rate_time_ = std::max(rate_time_, t);
  }

  void remember(const Measurement& m) {
    samples_version_ = ++samples_versions_;  // a new number: not restored by a rewind
    const auto i = static_cast<std::size_t>(m.sensor);
    if (i >= params_.sensors.size()) return;
    previous_[i] = latest_[i];
    UnderwaterSample& s = latest_[i];
    s.utime = m.utime;
    s.valid = true;
    std::copy_n(m.z.begin(), s.z.size(), s.z.begin());
  }

  // The initial position: the first kind in the list's order that gives one from its samples
  // (the ranges: trilaterated with the depth; else the USBL: two agreeing fixes). False while
  // none does.
  bool initial_position(Utime now, Eigen::Vector3d& position, Eigen::Matrix3d& covariance) const {
    const UnderwaterStart start{params_, latest_.data(), previous_.data(), now,
                                params_.init_window, params_.init_velocity_sigma,
                                input_.rotation(), gate<3>()};
    for (const KindFusion& kind : kKinds) {
      if (kind.initial_position != nullptr && kind.initial_position(start, position, covariance)) {
        return true;
      }
    }
    return false;
  }

  void try_initialize(Utime now) {
    // The vehicle starts with its depth and attitude, a first position, and the DVL's
    // velocity from its two latest samples when they are recent and agree: the start waits
    // for them up to init_window after everything else was at hand (normally one or two DVL
    // periods), then takes the velocity prior.
    if (!have_attitude_ || depth_sensor_ < 0 || !sample(depth_sensor_).valid) return;
    Eigen::Vector3d position;
    Eigen::Matrix3d position_covariance;
    if (!initial_position(now, position, position_covariance)) return;
    Eigen::Vector3d velocity;
    const bool measured = dvl_velocity(now, velocity);
    if (!measured && dvl_sensor_ >= 0) {
      if (start_wait_ == kNotWaiting) start_wait_ = now;
      if (now - start_wait_ < params_.init_window) return;
    }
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
    if (measured) {
      x0.template segment<3>(models::uw::kU) = velocity;
      // At the measured speed: a speed-dependent DVL noise is larger than its base.
      P0.template block<3, 3>(models::uw::kU, models::uw::kU) =
          sensor(dvl_sensor_).template noise_of<3>().covariance(velocity.norm());
    } else {
      P0.template block<3, 3>(models::uw::kU, models::uw::kU) =
          Eigen::Matrix3d::Identity() * (params_.init_velocity_sigma * params_.init_velocity_sigma);
    }
    if (filter_.initialize(x0, P0)) {
      initialized_ = true;
      time_ = now;
      start_wait_ = kNotWaiting;
    }
  }

  // The start's velocity: the DVL's latest sample when it and the one before are recent and
  // agree (their difference inside the gate on the sum of their R). One sample cannot be
  // told from an outlier: taken as the start's velocity with the DVL's small covariance, or
  // fused first after a start with the broad prior, an outlier pins the velocity and the
  // gate refuses the good samples after it until the run of refusals resets the filter (a
  // data-sheet DVL: 0.5 % of its samples, +-0.5 m/s against sigma 0.0085).
  bool dvl_velocity(Utime now, Eigen::Vector3d& velocity) const {
    if (dvl_sensor_ < 0) return false;
    const auto i = static_cast<std::size_t>(dvl_sensor_);
    const UnderwaterSample& latest = latest_[i];
    const UnderwaterSample& before = previous_[i];
    const auto recent = [&](const UnderwaterSample& s) {
      return s.valid && now - s.utime <= params_.init_window;
    };
    if (!recent(latest) || !recent(before)) return false;
    velocity = velocity_of(latest.z);
    const Eigen::Vector3d earlier = velocity_of(before.z);
    const auto& noise = sensor(dvl_sensor_).template noise_of<3>();
    const Eigen::Matrix3d S = noise.covariance(velocity.norm()) + noise.covariance(earlier.norm());
    const Eigen::Vector3d d = velocity - earlier;
    return gate<3>().accepts(d.dot(S.ldlt().solve(d)));
  }

  Filter prototype_;
  Filter filter_;
  Params params_;
  // A chi-square gate per measurement dimension, all at the section's probability.
  std::tuple<filter::ChiSquareGate<1>, filter::ChiSquareGate<2>, filter::ChiSquareGate<3>,
             filter::ChiSquareGate<4>, filter::ChiSquareGate<5>, filter::ChiSquareGate<6>>
      gates_;
  static_assert(std::tuple_size_v<decltype(gates_)> == Measurement::kMaxDim);
  // The sensors the start needs (indices into params_.sensors; -1: none): the first DVL and
  // depth.
  int dvl_sensor_, depth_sensor_;
  models::Attitude input_;
  models::RotationCache rotations_;  // of the AHRS samples, for the rewinds' second pass
  bool have_attitude_ = false;
  Utime rate_time_ = 0;  // the AHRS sample the smoothed rate last took
  bool initialized_ = false;
  Utime time_ = 0;
  // Since when the start has waited for two agreeing DVL samples (kNotWaiting: it has not).
  static constexpr Utime kNotWaiting = std::numeric_limits<Utime>::min();
  Utime start_wait_ = kNotWaiting;
  std::int64_t resets_ = 0;
  std::array<int, kSensorKindCount> rejection_runs_{};  // by kind: gate refusals in a row
  // By sensor: the latest sample and the one before, kept while the filter is not started.
  std::array<UnderwaterSample, Params::kMaxSensors> latest_{}, previous_{};
  std::uint64_t samples_version_ = 0;   // of the samples above
  std::uint64_t samples_versions_ = 0;  // versions given so far
};

}  // namespace kfloc::estimator

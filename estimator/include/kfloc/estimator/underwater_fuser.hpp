#pragma once
// The underwater vehicle as the fusion engine sees it (state and equations: docs/models.md).
// AHRS attitude is the process model's input (held between AHRS samples); DVL, depth,
// ranges and USBL fixes are measurement updates, each kind's in its own file
// (src/kinds/<name>.cpp: its noise policy, its chi-square gate, its run of refusals), called
// through the table the list of kinds generates. Initialisation: trilateration from the
// latest range of at least three beacons (within `init_window`) and the latest depth, or
// else the latest USBL fix; velocity from the latest DVL sample; sensor-error states
// (N = 11) start at zero with their stationary variance. A filter that keeps rejecting a
// kind's measurements (it lost track) or fails numerically is reset and initialised again;
// resets() counts it.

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
#include "kfloc/models/trilateration.hpp"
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
  // Per kind: a filter that refuses this many of the kind's measurements in a row has lost
  // track and is reset (0: never). Each kind's row gives its default and its key
  // (SensorKindInfo::rejection_limit).
  std::array<int, kSensorKindCount> max_consecutive_rejections{};
};
using UnderwaterParams = UnderwaterParamsT<models::uw::kStateDim>;

template <class Filter>
class UnderwaterFuser;

// The update of each kind whose list entry says `kind_file` (sensor_kind.hpp), defined in the
// kind's file src/kinds/<row>.cpp for every filter of KFLOC_UNDERWATER_FILTERS: called with
// the filter predicted to the measurement's time and the measurement's sensor entry.
namespace kinds {
#define KFLOC_UNDERWATER_UPDATE_kind_file(row)                                                 \
  template <class Filter>                                                                      \
  void row##_update(UnderwaterFuser<Filter>& fuser, const UnderwaterSensor& sensor,            \
                    const Measurement& m, UpdateRecord& out);
#define KFLOC_UNDERWATER_UPDATE_fuser(row)
#define KFLOC_UNDERWATER_UPDATE_DECLARATION(kind, row, update) KFLOC_UNDERWATER_UPDATE_##update(row)
KFLOC_ESTIMATOR_SENSOR_KINDS(KFLOC_UNDERWATER_UPDATE_DECLARATION)
#undef KFLOC_UNDERWATER_UPDATE_DECLARATION
#undef KFLOC_UNDERWATER_UPDATE_fuser
#undef KFLOC_UNDERWATER_UPDATE_kind_file
}  // namespace kinds

// The filters the underwater estimator builds (underwater_estimator.cpp: EKF or UKF of the
// three state dimensions); each kind's file compiles its update for these with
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
  KFLOC_UNDERWATER_UPDATE_INSTANCE(row, Ukf, models::uw::kAttitudeErrorStateDim)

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
        depth_sensor_(params_.first(SensorKind::Depth)),
        usbl_sensor_(params_.first(SensorKind::Usbl)) {
    for (std::size_t i = 0; i < params_.sensors.size(); ++i) {
      if (params_.sensors[i].kind == SensorKind::Range) {
        beacon_sensors_.push_back(static_cast<int>(i));
      }
    }
    if (beacon_sensors_.size() > latest_range_.size()) {
      throw std::invalid_argument("more than " + std::to_string(Params::kMaxBeacons) +
                                  " beacons are not supported");
    }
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

  // Whether measurements of `kind` are updates of this fuser (kinds::<row>_update).
  static bool updates(SensorKind kind) {
    return kUpdates[static_cast<std::size_t>(kind)] != nullptr;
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
    std::array<int, kSensorKindCount> rejection_runs{};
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
    s.rejection_runs = rejection_runs_;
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
    rejection_runs_ = s.rejection_runs;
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
    // Each kind's update is in its file (src/kinds/<name>.cpp); a measurement of a sensor this
    // estimator does not have, or of a kind it does not fuse, changes nothing.
    if (m.sensor < 0 || static_cast<std::size_t>(m.sensor) >= params_.sensors.size() ||
        params_.sensors[static_cast<std::size_t>(m.sensor)].kind != m.kind) {
      out.result = FuseResult::RejectedUnknownId;
      return;
    }
    const UpdateFn update = kUpdates[static_cast<std::size_t>(m.kind)];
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
    filter_ = prototype_;
    rejection_runs_.fill(0);
  }

 private:
  using UpdateFn = void (*)(UnderwaterFuser&, const UnderwaterSensor&, const Measurement&,
                           UpdateRecord&);
  // Indexed by SensorKind, from the list: kinds::<row>_update, or nullptr for what the fuser
  // does itself (the attitude input) or does not take (the indoor kinds).
#define KFLOC_UNDERWATER_UPDATE_kind_file(row) &kinds::row##_update<Filter>,
#define KFLOC_UNDERWATER_UPDATE_fuser(row) nullptr,
#define KFLOC_UNDERWATER_UPDATE_ENTRY(kind, row, update) KFLOC_UNDERWATER_UPDATE_##update(row)
  static constexpr UpdateFn kUpdates[] = {
      KFLOC_ESTIMATOR_SENSOR_KINDS(KFLOC_UNDERWATER_UPDATE_ENTRY)};
#undef KFLOC_UNDERWATER_UPDATE_ENTRY
#undef KFLOC_UNDERWATER_UPDATE_fuser
#undef KFLOC_UNDERWATER_UPDATE_kind_file
  static_assert(std::size(kUpdates) == kSensorKindCount);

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
  // Read only when a DVL sample is at hand, so only with a DVL.
  const filter::MeasurementNoise<3>& dvl_noise() const {
    return sensor(dvl_sensor_).template noise_of<3>();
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
      for (std::size_t i = 0; i < beacon_sensors_.size(); ++i) {
        if (beacon_sensors_[i] == m.sensor) latest_range_[i] = Sample{m.utime, true, {m.z[0]}};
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
    for (std::size_t i = 0; i < beacon_sensors_.size(); ++i) {
      const Sample& s = latest_range_[i];
      if (!s.valid || now - s.utime > params_.init_window) continue;
      const UnderwaterSensor& beacon = sensor(beacon_sensors_[i]);
      ranges.push_back({beacon.anchor, s.z[0],
                        std::sqrt(beacon.noise_of<1>().covariance(s.z[0])(0, 0))});
    }
    if (ranges.size() >= 3) {
      const double depth_sigma =
          std::sqrt(sensor(depth_sensor_).template noise_of<1>().base()(0, 0));
      const auto fix = models::trilaterate(ranges, latest_depth_.z[0], depth_sigma);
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
    covariance = fix.covariance(at, sensor(usbl_sensor_).template noise_of<3>().base());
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
      velocity_sigma = std::sqrt(dvl_noise().covariance(v.norm()).diagonal().maxCoeff());
    }
    const Eigen::Vector3d d = latest - previous - moved;
    const Eigen::Matrix3d S = latest_covariance + previous_covariance +
                              Eigen::Matrix3d::Identity() * (velocity_sigma * velocity_sigma * dt * dt);
    return gate<3>().accepts(d.dot(S.ldlt().solve(d)));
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
      P0.template block<3, 3>(models::uw::kU, models::uw::kU) = dvl_noise().covariance(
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
  // A chi-square gate per measurement dimension, all at the section's probability.
  std::tuple<filter::ChiSquareGate<1>, filter::ChiSquareGate<2>, filter::ChiSquareGate<3>,
             filter::ChiSquareGate<4>, filter::ChiSquareGate<5>, filter::ChiSquareGate<6>>
      gates_;
  static_assert(std::tuple_size_v<decltype(gates_)> == Measurement::kMaxDim);
  // The sensors the initialisation reads (indices into params_.sensors; -1: none): the first
  // DVL, depth and USBL, and every beacon in the section's order.
  int dvl_sensor_, depth_sensor_, usbl_sensor_;
  std::vector<int> beacon_sensors_;
  models::Attitude input_;
  models::RotationCache rotations_;  // of the AHRS samples, for the rewinds' second pass
  bool have_attitude_ = false;
  bool initialized_ = false;
  Utime time_ = 0;
  std::int64_t resets_ = 0;
  std::array<int, kSensorKindCount> rejection_runs_{};  // by kind: gate refusals in a row
  Sample latest_dvl_, latest_depth_, latest_usbl_, previous_usbl_;
  std::array<Sample, Params::kMaxBeacons> latest_range_;
  std::uint64_t samples_version_ = 0;   // of the samples above
  std::uint64_t samples_versions_ = 0;  // versions given so far
};

}  // namespace kfloc::estimator

#pragma once
// The indoor differential-drive robot as the fusion engine sees it (equations: docs/models.md,
// "Indoor robot").
//
// Odometry is the motion INPUT. A wheel_odometry_t at utime t with interval dt says "the robot
// moved by u = (ds, dth) over (t - dt, t]", u from the measured wheel travel and the nominal
// track. The filter is at its own time t_f (the last measurement it processed):
//   odometry (t, dt, u):  predict from t_f to t with  u (t - t_f) / dt,  i.e. the interval's
//                         mean rate over the part the filter has not yet covered. Normally
//                         t_f = t - dt (fraction 1); after a landmark update inside the
//                         interval t_f > t - dt (the remainder); after a lost message
//                         t_f < t - dt (the gap is bridged at this interval's rate).
//   landmark at t_s:      predict from t_f to t_s at the latest odometry rate u_last / dt_last
//                         (the rate of the interval ending at or before t_s), then update.
// The extrapolated part is not corrected when the next odometry tells the true motion; the
// error is (change of speed) x (time since the last odometry), at 100 Hz odometry well below
// a millimetre. The alternative, holding landmark updates until the odometry that covers them
// arrives, would need a second reordering stage inside the engine for a gain of that size.
// Without odometry for `odometry_timeout` s the rate is taken as zero (robot at rest).
// Every extrapolated step is marked with its span since the latest odometry, and the motion
// model widens its noise for it (unknown acceleration, and after the timeout unknown speed:
// indoor_motion.hpp), so a stalled odometry driver costs accuracy, not the track.
//
// Landmark updates: range-bearing to a landmark of the map (scenario world.landmarks), noise
// policy fixed or distance-adaptive with a full 2 x 2 base, chi-square gate. Association: an
// observation with an id >= 0 is matched by id (an id the map lacks is unassociable); an
// observation with id -1 is matched by nearest neighbour in Mahalanobis distance with
// `association: nearest`, and dropped with `association: id`. Unassociable observations are
// counted (unassociated()); a nearest-neighbour search whose best candidate fails the gate
// is reported as RejectedGate with that candidate's innovation (a gated false detection).
//
// Initialisation: the configured prior (x0, P0) at the time of the first measurement (for
// odometry, the start of its interval); with `initial: unknown` (global_start) no prior: the
// filter starts from the first scan the relocaliser accepts.
//
// Relocalisation (`relocalisation` section; docs/models.md): the observations of
// each LRF scan (one utime) are collected; when the next measurement after the scan arrives
// the scan is finished: its candidates and fused count go to the loss detector
// (filter/loss_detector.hpp). Once it says LOST, every finished scan is handed to the
// relocaliser (models/landmark_relocaliser.hpp) until it accepts a pose; the filter is then
// re-initialised at that pose and covariance at the scan's time (its observations are not
// fused again: they made the pose) and the track is RELOCALISING until `confirm_scans` good
// scans follow (TRACKING) or the detector fires again (LOST). While nothing fires, the
// tracking path is the one without relocalisation, bit for bit: the scan bookkeeping only
// counts. The scan buffer is fixed-size (part of the snapshot); the relocaliser's tables are
// allocated at construction. A relocalised pose that agrees with the filter's (chi-square on
// their difference) does not re-initialise: the loss was a false alarm (an over-confident
// filter whose gate rejects good observations), and the track is kept.

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kfloc/estimator/fuse_innovation.hpp"
#include "kfloc/estimator/fusion_records.hpp"
#include "kfloc/estimator/track_state.hpp"
#include "kfloc/filter/gating.hpp"
#include "kfloc/filter/loss_detector.hpp"
#include "kfloc/filter/innovation.hpp"
#include "kfloc/filter/measurement_noise.hpp"
#include "kfloc/models/indoor.hpp"
#include "kfloc/models/landmark_relocaliser.hpp"

namespace kfloc::estimator {

enum class AssociationMode { Id, Nearest };

struct IndoorParams {
  models::DiffDriveProcess process;
  std::vector<models::RangeBearing> landmarks;
  filter::MeasurementNoise<2> lrf_noise = filter::MeasurementNoise<2>::fixed(
      (filter::Covariance<2>() << 0.01, 0.0, 0.0, 1e-4).finished());
  double gate_probability = 0.999;
  AssociationMode association = AssociationMode::Id;
  filter::State<3> initial_state = filter::State<3>::Zero();
  filter::Covariance<3> initial_covariance = filter::Covariance<3>::Identity();
  double odometry_timeout = 0.5;  // s
  // Relocalisation (off unless configured).
  bool relocalisation = false;
  bool global_start = false;       // no prior: start from the first relocalisation
  filter::LossDetectorParams loss;
  models::RelocaliserParams relocaliser;
  // The LRF noise the relocaliser scores and fits with; none: the filter's (lrf_noise).
  std::optional<filter::MeasurementNoise<2>> relocaliser_noise;
  int confirm_scans = 3;           // good scans after a relocalisation: tracking again
  double keep_distance = 0.5;      // m: a relocalised pose this close to the filter's...
  double keep_angle = 0.0873;      // rad: ...and this: the track is kept (a false alarm)
};

template <class Filter>
class IndoorFuser {
 public:
  using Process = models::DiffDriveProcess;
  static constexpr int N = Process::N;

  IndoorFuser(Filter prototype, IndoorParams params)
      : prototype_(prototype),
        filter_(prototype),
        params_(std::move(params)),
        gate_(params_.gate_probability),
        loss_(params_.loss) {
    if (params_.relocalisation) {
      relocaliser_ = models::LandmarkRelocaliser(
          params_.landmarks,
          params_.relocaliser_noise ? *params_.relocaliser_noise : params_.lrf_noise,
          params_.relocaliser);
    }
    if (params_.global_start) track_ = TrackState::Lost;
  }

  static const char* frame() { return "floor"; }
  static std::vector<std::string> state_names() { return {"x", "y", "theta"}; }

  bool initialized() const { return initialized_; }
  Utime time() const { return time_; }
  std::int64_t resets() const { return resets_; }
  const Filter& filter() const { return filter_; }
  const IndoorParams& params() const { return params_; }
  // Landmark observations that could not be associated (no or unknown id, or the nearest
  // candidate outside the gate), and nearest-neighbour choices with several candidates inside.
  std::int64_t unassociated() const { return unassociated_; }
  std::int64_t ambiguous() const { return ambiguous_; }
  // Relocalisation: the track's state, accepted relocalisations, detected losses.
  TrackState track_state() const { return track_; }
  std::int64_t relocalisations() const { return relocalisations_; }
  std::int64_t losses() const { return losses_; }
  // Losses the relocaliser did not confirm: the scan's pose was the filter's.
  std::int64_t false_alarms() const { return false_alarms_; }

  // The latest odometry rate: extrapolation beyond the last interval uses it.
  struct Rate {
    models::OdometryIncrement per_second;  // ds/dt, dth/dt
    Utime end = 0;
    bool known = false;
  };

  // The observations of the LRF scan being received (one utime), for the loss detector and
  // the relocaliser.
  struct Scan {
    bool open = false;
    Utime utime = 0;
    int candidates = 0;  // observations that could update the filter (Fused or RejectedGate)
    int fused = 0;
    int count = 0;       // kept in `observations` (at most kMaxObservations)
    std::array<models::ScanObservation, models::LandmarkRelocaliser::kMaxObservations>
        observations{};
  };

  // Everything apply() changes, for the engine's rewinds: fixed size, copied without
  // allocating.
  struct Snapshot {
    Filter filter;
    bool initialized = false;
    Utime time = 0;
    Rate rate;
    std::int64_t resets = 0, unassociated = 0, ambiguous = 0;
    Scan scan;
    filter::LossDetector loss;
    TrackState track = TrackState::Tracking;
    int good_run = 0;
    std::int64_t relocalisations = 0, losses = 0, false_alarms = 0;
  };
  void save(Snapshot& s) const {
    s.filter = filter_;
    s.initialized = initialized_;
    s.time = time_;
    s.rate = rate_;
    s.resets = resets_;
    s.unassociated = unassociated_;
    s.ambiguous = ambiguous_;
    s.scan = scan_;
    s.loss = loss_;
    s.track = track_;
    s.good_run = good_run_;
    s.relocalisations = relocalisations_;
    s.losses = losses_;
    s.false_alarms = false_alarms_;
  }
  void restore(const Snapshot& s) {
    filter_ = s.filter;
    initialized_ = s.initialized;
    time_ = s.time;
    rate_ = s.rate;
    resets_ = s.resets;
    unassociated_ = s.unassociated;
    ambiguous_ = s.ambiguous;
    scan_ = s.scan;
    loss_ = s.loss;
    track_ = s.track;
    good_run_ = s.good_run;
    relocalisations_ = s.relocalisations;
    losses_ = s.losses;
    false_alarms_ = s.false_alarms;
  }

  void apply(const Measurement& m, UpdateRecord& out) {
    out.sensor = m.sensor;
    out.kind = m.kind;
    out.id = m.id;
    out.utime = m.utime;
    if (params_.relocalisation && scan_.open &&
        (m.kind != SensorKind::Landmark || m.utime != scan_.utime)) {
      finish_scan();
    }
    switch (m.kind) {
      case SensorKind::Odometry:
        if (waiting_for_pose()) {
          take_rate(m, out);
          return;
        }
        apply_odometry(m, out);
        return;
      case SensorKind::Landmark:
        if (waiting_for_pose()) {
          collect(m, out);
          out.result = FuseResult::Initialising;
          return;
        }
        apply_landmark(m, out);
        if (params_.relocalisation) collect(m, out);
        return;
      default:
        out.result = FuseResult::RejectedInvalid;
    }
  }

  // The estimate at t >= time(), extrapolated from the last odometry (its rate, with the
  // extrapolation noise); the fuser is not changed.
  bool estimate_at(Utime t, Estimate& out) const {
    if (!initialized_) return false;
    Filter copy = filter_;
    const Utime at = time_;
    if (t > at && !predict(copy, extrapolation(rate_, at, t), t - at)) return false;
    out.set_belief(t, copy);
    // Planar robot: z is 0 and known exactly (variance 0), heading is not a position.
    out.position = Eigen::Vector3d(copy.state()[0], copy.state()[1], 0.0);
    out.position_covariance.setZero();
    out.position_covariance.template topLeftCorner<2, 2>() =
        copy.covariance().template topLeftCorner<2, 2>();
    // Level on the floor: roll and pitch 0 and known; yaw is the heading state.
    out.attitude = Eigen::Vector3d(0.0, 0.0, copy.state()[2]);
    out.attitude_covariance.setZero();
    out.attitude_covariance(2, 2) = copy.covariance()(2, 2);
    return true;
  }

  void reset() {
    if (initialized_) ++resets_;
    initialized_ = false;
    filter_ = prototype_;
    rate_.known = false;
    scan_.open = false;
    loss_.reset();
    good_run_ = 0;
    track_ = params_.global_start ? TrackState::Lost : TrackState::Tracking;
  }

 private:
  // Global localisation before the first accepted pose: no prior to start from.
  bool waiting_for_pose() const { return params_.global_start && !initialized_; }

  // Before the first pose the odometry only tells the rate (for the extrapolation from the
  // relocalised scan to the next odometry).
  void take_rate(const Measurement& m, UpdateRecord& out) {
    const double dt = m.aux;
    if (!(dt > 0.0)) {
      out.result = FuseResult::RejectedInvalid;
      return;
    }
    const models::OdometryIncrement u = params_.process.from_wheels(m.z[OdometryZ::delta_left],
                                                                 m.z[OdometryZ::delta_right]);
    rate_.per_second = {u.ds / dt, u.dth / dt};
    rate_.end = m.utime;
    rate_.known = true;
    out.result = FuseResult::Initialising;
  }

  // One observation of the current scan (opened by its first observation).
  void collect(const Measurement& m, const UpdateRecord& out) {
    if (!scan_.open) {
      scan_.open = true;
      scan_.utime = m.utime;
      scan_.candidates = scan_.fused = scan_.count = 0;
    }
    if (out.result == FuseResult::Fused || out.result == FuseResult::RejectedGate) {
      ++scan_.candidates;
      if (out.result == FuseResult::Fused) ++scan_.fused;
    }
    if (scan_.count < static_cast<int>(scan_.observations.size()) && m.finite()) {
      scan_.observations[static_cast<std::size_t>(scan_.count++)] = {
          m.z[LandmarkZ::range], m.z[LandmarkZ::bearing], m.id};
    }
  }

  // The relocalised pose and the filter's are the same pose: they are within keep_distance and
  // keep_angle of each other, or their difference d passes the chi-square test of two
  // independent estimates, d' (P_filter + P_reloc)^-1 d <= 16.27 (3 dof, 0.999). Then the
  // detector fired on a filter whose innovations are inconsistent (an over-confident P, e.g. a
  // fixed R far below the sensor's real noise; its relocalised P is over-confident too, as it
  // uses the same R) but whose pose is right: it keeps its track.
  bool agrees_with_track(const models::Relocalisation& r) const {
    constexpr double kAgreeGate = 16.27;
    filter::Vector<3> d = filter_.state() - r.x;
    d[2] = filter::wrap_angle(d[2]);
    if (d.head<2>().norm() <= params_.keep_distance && std::fabs(d[2]) <= params_.keep_angle) {
      return true;
    }
    const filter::Covariance<3> S = filter_.covariance() + r.P;
    const Eigen::LDLT<filter::Covariance<3>> ldlt(S);
    if (ldlt.info() != Eigen::Success) return false;
    return d.dot(ldlt.solve(d)) <= kAgreeGate;
  }

  // The scan is complete: judge it, and relocalise from it while lost.
  void finish_scan() {
    scan_.open = false;
    if (!waiting_for_pose()) {
      const auto verdict = loss_.scan(scan_.candidates, scan_.fused);
      if (track_ == TrackState::Relocalising && verdict == filter::LossDetector::Verdict::Good &&
          ++good_run_ >= params_.confirm_scans) {
        track_ = TrackState::Tracking;
      }
      if (track_ != TrackState::Lost && loss_.lost()) {
        track_ = TrackState::Lost;
        ++losses_;
      }
    }
    if (track_ != TrackState::Lost) return;
    const filter::State<3> current = filter_.state();
    const models::Relocalisation r = relocaliser_.relocalise(
        scan_.observations.data(), scan_.count, initialized_ ? &current : nullptr);
    if (!r.found) return;
    if (initialized_ && agrees_with_track(r)) {  // the scan confirms the track: a false alarm
      loss_.reset();
      track_ = TrackState::Tracking;
      ++false_alarms_;
      return;
    }
    if (!filter_.initialize(r.x, r.P)) return;
    initialized_ = true;
    time_ = std::max(time_, scan_.utime);  // the pose is the scan's: nothing before it matters
    if (!rate_.known) rate_.end = time_;   // no odometry yet: what follows is extrapolated
    loss_.reset();
    good_run_ = 0;
    track_ = TrackState::Relocalising;
    ++relocalisations_;
  }

  void apply_odometry(const Measurement& m, UpdateRecord& out) {
    const double dt = m.aux;
    if (!(dt > 0.0)) {
      out.result = FuseResult::RejectedInvalid;
      return;
    }
    const Utime start = m.utime - to_utime(dt);
    if (!initialized_ && !initialize(start)) {
      out.result = FuseResult::RejectedNumeric;
      return;
    }
    out.result = odometry_step(filter_, time_, rate_, m) ? FuseResult::Input
                                                         : FuseResult::RejectedNumeric;
  }

  // What the odometry has told: the latest interval's rate and the time it ended.
  // Predicts `f` from `time` to the end of odometry interval m (aux = dt > 0) with the part
  // of its travel not yet covered, and takes its rate. False when P could not take the step
  // (the motion up to m.utime counts as accounted for all the same).
  bool odometry_step(Filter& f, Utime& time, Rate& rate, const Measurement& m) const {
    const double dt = m.aux;
    const Utime start = m.utime - to_utime(dt);
    const models::OdometryIncrement u = params_.process.from_wheels(m.z[OdometryZ::delta_left],
                                                                 m.z[OdometryZ::delta_right]);
    bool ok = true;
    if (m.utime > time) {
      const double fraction = to_seconds(m.utime - time) / dt;
      models::OdometryIncrement step{u.ds * fraction, u.dth * fraction};
      if (start > time) {  // a gap before this interval, bridged at its rate: not observed
        step.extrapolated_from = std::max(0.0, to_seconds(time - rate.end));
        step.extrapolated_to = std::max(0.0, to_seconds(start - rate.end));
      }
      ok = predict(f, step, m.utime - time);
      time = m.utime;
    }
    rate.per_second = {u.ds / dt, u.dth / dt};
    rate.end = m.utime;
    rate.known = true;
    return ok;
  }

  void apply_landmark(const Measurement& m, UpdateRecord& out) {
    if (!initialized_ && !initialize(m.utime)) {
      out.result = FuseResult::RejectedNumeric;
      return;
    }
    if (m.utime > time_) {
      if (!predict(filter_, extrapolation(rate_, time_, m.utime), m.utime - time_)) {
        out.result = FuseResult::RejectedNumeric;
        return;
      }
      time_ = m.utime;
    }
    const filter::Vector<2> z(m.z[LandmarkZ::range], m.z[LandmarkZ::bearing]);
    if (m.id >= 0) {
      const models::RangeBearing* lm = landmark_by_id(m.id);
      if (lm == nullptr) {
        ++unassociated_;
        out.result = FuseResult::RejectedUnknownId;
        return;
      }
      const auto R = params_.lrf_noise.covariance_for(*lm, filter_.state());
      fuse_innovation(filter_, filter_.innovate(*lm, z, R, gate_), out);
      return;
    }
    if (params_.association == AssociationMode::Id || params_.landmarks.empty()) {
      ++unassociated_;
      out.result = FuseResult::RejectedUnknownId;
      return;
    }
    const auto a = models::nearest_landmark(filter_, params_.landmarks.data(),
                                            params_.landmarks.size(), z, params_.lrf_noise, gate_);
    if (a.best < 0) {
      ++unassociated_;
      out.result = FuseResult::RejectedUnknownId;
      return;
    }
    if (a.in_gate > 1) ++ambiguous_;
    out.id = params_.landmarks[static_cast<std::size_t>(a.best)].id();
    if (a.index < 0) ++unassociated_;
    fuse_innovation(filter_, a.innovation, out);
  }

  // The motion assumed over (from, to] without odometry for it: the latest rate, or rest;
  // marked as extrapolated since the end of the latest odometry (or the initialisation).
  models::OdometryIncrement extrapolation(const Rate& rate, Utime from, Utime to) const {
    models::OdometryIncrement u;
    if (rate.known && to_seconds(to - rate.end) <= params_.odometry_timeout) {
      const double span = to_seconds(to - from);
      u.ds = rate.per_second.ds * span;
      u.dth = rate.per_second.dth * span;
    }
    u.extrapolated_from = std::max(0.0, to_seconds(from - rate.end));
    u.extrapolated_to = std::max(0.0, to_seconds(to - rate.end));
    return u;
  }

  bool predict(Filter& f, const models::OdometryIncrement& u, Utime span) const {
    return f.predict(params_.process, u, to_seconds(span)) == filter::PredictStatus::Ok;
  }

  const models::RangeBearing* landmark_by_id(int id) const {
    for (const auto& lm : params_.landmarks) {
      if (lm.id() == id) return &lm;
    }
    return nullptr;
  }

  bool initialize(Utime t) {
    if (!filter_.initialize(params_.initial_state, params_.initial_covariance)) return false;
    initialized_ = true;
    time_ = t;
    rate_.end = t;  // no odometry yet: what follows is extrapolated (at rest)
    return true;
  }

  Filter prototype_;
  Filter filter_;
  IndoorParams params_;
  filter::ChiSquareGate<2> gate_;
  bool initialized_ = false;
  Utime time_ = 0;
  Rate rate_;
  std::int64_t resets_ = 0;
  std::int64_t unassociated_ = 0;
  std::int64_t ambiguous_ = 0;
  models::LandmarkRelocaliser relocaliser_;  // configuration and scratch: not in snapshots
  Scan scan_;
  filter::LossDetector loss_;
  TrackState track_ = TrackState::Tracking;
  int good_run_ = 0;
  std::int64_t relocalisations_ = 0;
  std::int64_t losses_ = 0;
  std::int64_t false_alarms_ = 0;
};

}  // namespace kfloc::estimator

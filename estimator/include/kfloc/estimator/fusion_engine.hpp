#pragma once
// Fusion by measurement time, not by arrival. Measurements from separate processes arrive
// late and out of order; the engine holds them in a time-ordered buffer and fuses a
// measurement only once the newest data time has passed it by the lag horizon, so that
// anything arriving within the horizon is fused in its right place. What is older than
// the last fused time is too late: counted and dropped. The result depends only on the
// sequence of inputs, so a replay of a log gives what the live run gave.
//
// Time is input too (DataClock): a measurement time outside [0, kMaxUtime] is invalid, one
// too far ahead of the engine's "now" is rejected as Future, and a jump of the data clock
// that several sensors confirm restarts the engine (queue cleared, fuser reset) at the new
// time. The same measurement (sensor, utime, seq, part) delivered twice is fused once.
//
// Fuser concept (one per vehicle model, e.g. UnderwaterFuser<Filter>):
//   void apply(const Measurement& m, UpdateRecord& out);  // predict to m.utime, then fuse
//   bool initialized() const;
//   bool estimate_at(Utime t, Estimate& out) const;        // prediction to t, filter kept
//   bool estimate_at(Utime t, const Measurement* pending, std::size_t n, Estimate& out) const;
//                                                          // the same, with the queued
//                                                          // inputs (attitude, odometry)
//   Utime time() const;                                    // filter time
//   void reset();                                          // back to uninitialised

#include <array>
#include <cstddef>
#include <limits>

#include "kfloc/estimator/data_clock.hpp"
#include "kfloc/estimator/fusion_records.hpp"
#include "kfloc/estimator/time_ordered_buffer.hpp"

namespace kfloc::estimator {

struct EngineOptions {
  Utime lag = 300000;           // us: how long to wait for late measurements
  std::size_t capacity = 4096;  // measurements waiting (>= total rate x lag, with margin)
  DataClockOptions clock;       // time sanity
};

template <class Fuser>
class FusionEngine {
 public:
  using Options = EngineOptions;

  FusionEngine(Fuser fuser, Options options)
      : fuser_(std::move(fuser)),
        options_(options),
        buffer_(options.capacity),
        clock_(options.clock) {}

  // Queues a measurement. Returns Input when queued, or why it was dropped.
  FuseResult push(Measurement m) {
    if (!m.finite() || !valid_utime(m.utime)) return FuseResult::RejectedInvalid;
    switch (clock_.judge(m.utime, m.arrival, m.sensor)) {
      case DataClock::Verdict::Future:
        return FuseResult::Future;
      case DataClock::Verdict::FarBehind:
        return FuseResult::Late;
      case DataClock::Verdict::Jump:
        restart();
        clock_.restart(m.utime, m.arrival);
        break;
      case DataClock::Verdict::Accept:
        break;
    }
    if (m.utime < fused_until_ || (m.utime == fused_until_ && fused_at_end_full())) {
      return FuseResult::Late;
    }
    if (is_duplicate(m)) return FuseResult::Duplicate;
    m.order = next_order_++;
    if (!buffer_.insert(m)) return FuseResult::Overflow;
    clock_.accept(m.utime, m.arrival);
    if (m.utime > newest_) newest_ = m.utime;
    return FuseResult::Input;
  }

  // Fuses every queued measurement older than newest data time - lag, in time order,
  // calling on_record(const UpdateRecord&) after each. Returns how many were fused.
  template <class OnRecord>
  std::size_t advance(OnRecord&& on_record) {
    if (newest_ == kNever) return 0;
    return fuse_until(newest_ - options_.lag, on_record);
  }

  // Fuses everything queued (end of a log, or shutdown).
  template <class OnRecord>
  std::size_t flush(OnRecord&& on_record) {
    return fuse_until(newest_, on_record);
  }

  // The newest measurement time accepted: the engine's notion of "now".
  Utime newest() const { return newest_; }
  // Times the data clock jumped (confirmed by several sensors) and the engine restarted.
  std::int64_t clock_jumps() const { return clock_.jumps(); }
  Utime fused_until() const { return fused_until_; }
  std::size_t queued() const { return buffer_.size(); }
  // The queued measurements, in fusion order (queued() of them).
  const Measurement* pending() const { return buffer_.data(); }
  const Fuser& fuser() const { return fuser_; }
  Fuser& fuser() { return fuser_; }

 private:
  template <class OnRecord>
  std::size_t fuse_until(Utime until, OnRecord& on_record) {
    std::size_t count = 0;
    while (count < buffer_.size() && buffer_[count].utime <= until) {
      const Measurement& m = buffer_[count];
      record_ = UpdateRecord{};
      fuser_.apply(m, record_);
      remember_fused(m);
      fused_until_ = m.utime;
      on_record(record_);
      ++count;
    }
    buffer_.pop_front(count);
    return count;
  }

  // A measurement already queued, or already fused at the last fused time (anything
  // older is late anyway).
  bool is_duplicate(const Measurement& m) const {
    if (buffer_.contains(m)) return true;
    if (m.utime != fused_until_) return false;
    for (std::size_t i = 0; i < fused_at_end_count_; ++i) {
      if (fused_at_end_[i].same_as(m)) return true;
    }
    return false;
  }

  // Keys of the measurements fused at the newest fused time. When more share one time
  // than the list holds, the list saturates and further ones at that time are late.
  bool fused_at_end_full() const { return fused_at_end_count_ == fused_at_end_.size(); }
  void remember_fused(const Measurement& m) {
    if (m.utime != fused_until_) fused_at_end_count_ = 0;
    if (fused_at_end_count_ < fused_at_end_.size()) {
      fused_at_end_[fused_at_end_count_++] = MeasurementKey::of(m);
    }
  }

  // After a confirmed jump of the data clock: nothing queued or fused before counts.
  void restart() {
    buffer_.clear();
    fuser_.reset();
    newest_ = kNever;
    fused_until_ = kNever;
    fused_at_end_count_ = 0;
  }

  Fuser fuser_;
  Options options_;
  TimeOrderedBuffer buffer_;
  DataClock clock_;
  std::array<MeasurementKey, 64> fused_at_end_{};
  std::size_t fused_at_end_count_ = 0;
  UpdateRecord record_;
  static constexpr Utime kNever = std::numeric_limits<Utime>::min();
  Utime newest_ = kNever;
  Utime fused_until_ = kNever;
  std::int64_t next_order_ = 0;
};

}  // namespace kfloc::estimator

#pragma once
// Fusion by measurement time, at once. A measurement that is not older than the newest
// fused one is fused the moment it arrives. Measurements from separate processes arrive
// late and out of order: a late one inside the lag horizon rewinds the filter to the
// snapshot taken after the measurement just before it (in time order) and fuses it and
// every later one again, in order (ethzasl_msf re-propagates from its state buffer the
// same way). So the state after any arrival order inside the horizon equals, bit for bit,
// the state after fusing the same measurements in time order, and no estimate waits for
// the horizon. Older than the horizon a measurement is late: counted and dropped.
//
// The horizon (`lag`, in measurement time) is a history of the measurements fused in it,
// each with the fuser's snapshot after it, in a ring of fixed capacity allocated at
// construction: fusing, rewinding and pruning allocate nothing. The ring has one slot more
// than the horizon holds: the slot before the oldest entry keeps the snapshot to rewind to
// when a measurement is older than all of them (the base), so the oldest entry leaving the
// horizon makes its snapshot the base without copying it.
//
// Time is input too (DataClock): a measurement time outside [0, kMaxUtime] is invalid, one
// too far ahead of the engine's "now" is rejected as Future, and a jump of the data clock
// that several sensors confirm restarts the engine (history cleared, fuser reset) at the new
// time. The same measurement (sensor, utime, seq, part) delivered twice is fused once.
//
// Fuser concept (one per vehicle model, e.g. UnderwaterFuser<Filter>):
//   void apply(const Measurement& m, UpdateRecord& out);  // predict to m.utime, then fuse
//   using Snapshot = ...;                                  // its whole changing state,
//   void save(Snapshot& s) const; void restore(const Snapshot& s);  // fixed size
//   bool initialized() const;
//   bool estimate_at(Utime t, Estimate& out) const;        // prediction to t, fuser kept
//   void reset();                                          // back to uninitialised

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "kfloc/estimator/data_clock.hpp"
#include "kfloc/estimator/fusion_records.hpp"

namespace kfloc::estimator {

struct EngineOptions {
  Utime lag = 300000;           // us: the horizon inside which late measurements are re-fused
  std::size_t capacity = 1024;  // measurements the horizon holds at most (>= rate x lag)
  DataClockOptions clock;       // time sanity
};

// What the engine tells its user while it fuses.
//   on_time(t): a measurement at t is about to be fused in order; the fuser is still at the
//               previous fused time (the moment to publish predictions up to t).
//   on_record(record, end): a measurement was processed; `end` is the time of the newest
//               fused measurement, whose state is the fuser's now (later than record.utime
//               after a rewind).
template <class Fuser>
class FusionEngine {
 public:
  using Options = EngineOptions;
  using Snapshot = typename Fuser::Snapshot;

  FusionEngine(Fuser fuser, Options options)
      : fuser_(std::move(fuser)), options_(options), clock_(options.clock) {
    history_.resize(std::max<std::size_t>(options_.capacity, 2) + 1);
    fuser_.save(base());
  }

  // Fuses a measurement now (or re-fuses the horizon from its place); returns the result of
  // its own fusion, or why it was dropped.
  template <class Sink>
  FuseResult push(Measurement m, Sink& sink) {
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
    if (count_ == history_.size() - 1) drop_oldest();  // full: the horizon shrinks
    if (m.utime <= horizon_start_) return FuseResult::Late;
    if (contains(m)) return FuseResult::Duplicate;
    m.order = next_order_++;
    clock_.accept(m.utime, m.arrival);

    // In order, m is fused now; late, the fuser goes back to the state before it and
    // fuses it and everything after it again, in order.
    const std::size_t at = insert_position(m);
    const bool late = at < count_;
    if (!late) sink.on_time(m.utime);
    insert_at(at, m);
    if (late) {
      fuser_.restore(at == 0 ? base() : history_[slot(at - 1)].after);
      ++rewinds_;
      refused_ += count_ - at - 1;
    }
    for (std::size_t i = at; i < count_; ++i) {
      Entry& e = history_[slot(i)];
      UpdateRecord& r = i == at ? record_ : replayed_;
      r = UpdateRecord{};
      fuser_.apply(e.m, r);
      fuser_.save(e.after);
    }
    prune();
    sink.on_record(record_, fused_until());
    return record_.result;
  }

  // The newest accepted measurement time: the engine's notion of "now".
  Utime newest() const { return clock_.started() ? clock_.now() : kNever; }
  // The time of the newest fused measurement: the fuser's state is at it.
  Utime fused_until() const {
    return count_ > 0 ? history_[slot(count_ - 1)].m.utime : horizon_start_;
  }
  // Late arrivals that rewound the filter, and the measurements fused again for them.
  std::int64_t rewinds() const { return rewinds_; }
  std::int64_t refused() const { return refused_; }
  // Times the data clock jumped (confirmed by several sensors) and the engine restarted.
  std::int64_t clock_jumps() const { return clock_.jumps(); }
  const Fuser& fuser() const { return fuser_; }
  Fuser& fuser() { return fuser_; }

 private:
  struct Entry {
    Measurement m;
    Snapshot after;  // the fuser after m
  };

  // The history is a ring: index i (0 = oldest) lives in history_[slot(i)], and the base in
  // the slot before index 0.
  // (head_ and i are below the size: a subtraction instead of the division of a modulo, which
  // the loops over the history pay for every entry.)
  std::size_t slot(std::size_t i) const {
    const std::size_t j = head_ + i;
    return j < history_.size() ? j : j - history_.size();
  }
  Snapshot& base() { return history_[slot(history_.size() - 1)].after; }

  // Time order of fusion: (utime, sensor, id), arrival order breaking a tie of all three,
  // so that the result does not depend on the order of arrival.
  static bool earlier(const Measurement& a, const Measurement& b) {
    if (a.utime != b.utime) return a.utime < b.utime;
    if (a.sensor != b.sensor) return a.sensor < b.sensor;
    if (a.id != b.id) return a.id < b.id;
    return a.order < b.order;
  }

  // First index whose measurement is later than m (binary search over the ring).
  std::size_t insert_position(const Measurement& m) const {
    std::size_t lo = 0, hi = count_;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (earlier(m, history_[slot(mid)].m)) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    return lo;
  }

  // Whether the same measurement (MeasurementKey) is in the horizon already.
  bool contains(const Measurement& m) const {
    std::size_t lo = 0, hi = count_;
    while (lo < hi) {  // first index with utime >= m.utime
      const std::size_t mid = lo + (hi - lo) / 2;
      if (history_[slot(mid)].m.utime < m.utime) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    for (std::size_t i = lo; i < count_ && history_[slot(i)].m.utime == m.utime; ++i) {
      if (MeasurementKey::of(history_[slot(i)].m).same_as(m)) return true;
    }
    return false;
  }

  void insert_at(std::size_t at, const Measurement& m) {
    for (std::size_t i = count_; i > at; --i) history_[slot(i)].m = history_[slot(i - 1)].m;
    history_[slot(at)].m = m;
    ++count_;
  }

  // The oldest entry leaves the horizon: its slot, with its snapshot, becomes the base.
  void drop_oldest() {
    horizon_start_ = history_[slot(0)].m.utime;
    head_ = slot(1);
    --count_;
  }

  // Keeps the measurements of the last `lag` (and at least the newest one).
  void prune() {
    const Utime keep_from = saturating_sub(newest(), options_.lag);
    while (count_ > 1 && history_[slot(0)].m.utime < keep_from) drop_oldest();
  }

  // After a confirmed jump of the data clock: nothing fused before counts.
  void restart() {
    fuser_.reset();
    head_ = count_ = 0;
    fuser_.save(base());
    horizon_start_ = kNever;
  }

  static constexpr Utime kNever = std::numeric_limits<Utime>::min();
  Fuser fuser_;
  Options options_;
  DataClock clock_;
  std::vector<Entry> history_;  // capacity fixed at construction (+ 1 for the base)
  std::size_t head_ = 0, count_ = 0;
  Utime horizon_start_ = kNever;  // measurements at or before it are late
  UpdateRecord record_, replayed_;
  std::int64_t next_order_ = 0, rewinds_ = 0, refused_ = 0;
};

}  // namespace kfloc::estimator

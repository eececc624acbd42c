#pragma once
// Fusion by measurement time, not by arrival. Measurements from separate processes arrive
// late and out of order; the engine holds them in a time-ordered buffer and fuses a
// measurement only once the newest data time has passed it by the lag horizon, so that
// anything arriving within the horizon is fused in its right place. What is older than
// the last fused time is too late: counted and dropped. The result depends only on the
// sequence of inputs, so a replay of a log gives what the live run gave.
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

#include <cstddef>
#include <limits>

#include "kfloc/estimator/fusion_records.hpp"
#include "kfloc/estimator/time_ordered_buffer.hpp"

namespace kfloc::estimator {

struct EngineOptions {
  Utime lag = 300000;           // us: how long to wait for late measurements
  std::size_t capacity = 4096;  // measurements waiting (>= total rate x lag, with margin)
};

template <class Fuser>
class FusionEngine {
 public:
  using Options = EngineOptions;

  FusionEngine(Fuser fuser, Options options)
      : fuser_(std::move(fuser)), options_(options), buffer_(options.capacity) {}

  // Queues a measurement. Returns Input when queued, or why it was dropped.
  FuseResult push(Measurement m) {
    if (!m.finite()) return FuseResult::RejectedInvalid;
    if (m.utime < fused_until_) return FuseResult::Late;
    m.order = next_order_++;
    if (!buffer_.insert(m)) return FuseResult::Overflow;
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

  // The newest measurement time seen: the engine's notion of "now".
  Utime newest() const { return newest_; }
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
      fused_until_ = m.utime;
      on_record(record_);
      ++count;
    }
    buffer_.pop_front(count);
    return count;
  }

  Fuser fuser_;
  Options options_;
  TimeOrderedBuffer buffer_;
  UpdateRecord record_;
  static constexpr Utime kNever = std::numeric_limits<Utime>::min();
  Utime newest_ = kNever;
  Utime fused_until_ = kNever;
  std::int64_t next_order_ = 0;
};

}  // namespace kfloc::estimator

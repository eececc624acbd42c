#pragma once
// The estimator's own notion of "now", so that one message cannot move it. Now is the
// newest accepted measurement time, and the wall-clock arrival time at which it came.
// A measurement may run ahead of now by a tolerance (sensor latencies differ) plus what
// the data clock can have advanced since, the wall time elapsed times the fastest data
// rate (a simulator at --speed 10 runs data time 10x the wall clock). Beyond that it is
// in the future: rejected. A measurement far behind now is a clock-jump candidate too.
//
// A real jump of the data clock (a restarted simulator, a vehicle clock stepped by NTP)
// moves every sensor at once, so a jump is taken only when `confirmations` different
// sensors have each been rejected in a row, at times consistent with one another; any
// accepted measurement in between clears the candidates. One bad sensor, however often it
// repeats itself, cannot move the clock.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "kfloc/common/clock.hpp"

namespace kfloc::estimator {

struct DataClockOptions {
  Utime future_tolerance = 500000;  // us a measurement may be ahead of now
  double max_rate = 20.0;           // data seconds per wall second, at most
  Utime jump_behind = 5000000;      // us behind now: a clock-jump candidate, not just late
  int confirmations = 3;            // distinct sensors that must agree on a jump
};

class DataClock {
 public:
  enum class Verdict { Accept, Future, FarBehind, Jump };
  static constexpr int kMaxConfirmations = 4;

  explicit DataClock(DataClockOptions options = {}) : options_(options) {
    options_.confirmations = std::clamp(options_.confirmations, 1, kMaxConfirmations);
  }

  // Judges a valid measurement time (valid_utime()) that arrived at wall time `arrival`
  // from `sensor`. Jump: enough sensors agree that the data clock moved; the caller
  // restarts from this measurement (restart()).
  Verdict judge(Utime utime, Utime arrival, int sensor) {
    if (!started_) return Verdict::Accept;
    Verdict v = Verdict::Accept;
    if (utime > saturating_add(now_, allowed_ahead(arrival))) {
      v = Verdict::Future;
    } else if (utime < saturating_sub(now_, options_.jump_behind)) {
      v = Verdict::FarBehind;
    }
    if (v == Verdict::Accept) return v;
    return confirm(utime, arrival, sensor) ? Verdict::Jump : v;
  }

  // A measurement was taken: it may advance now.
  void accept(Utime utime, Utime arrival) {
    candidates_ = 0;
    if (!started_ || utime > now_) {
      now_ = utime;
      now_arrival_ = arrival;
      started_ = true;
    }
  }

  // Starts again from a measurement after a confirmed jump.
  void restart(Utime utime, Utime arrival) {
    started_ = false;
    ++jumps_;
    accept(utime, arrival);
  }

  bool started() const { return started_; }
  Utime now() const { return now_; }
  std::int64_t jumps() const { return jumps_; }
  const DataClockOptions& options() const { return options_; }

 private:
  struct Candidate {
    Utime utime = 0, arrival = 0;
    int sensor = -1;
  };

  // Tolerance plus the wall time since now was set, at the fastest data rate.
  Utime allowed_ahead(Utime arrival) const {
    const Utime wall = std::max<Utime>(0, saturating_sub(arrival, now_arrival_));
    return saturating_add(options_.future_tolerance,
                          to_utime_clamped(to_seconds(wall) * options_.max_rate));
  }

  bool consistent(const Candidate& c, Utime utime, Utime arrival) const {
    const Utime wall = saturating_sub(arrival, c.arrival);
    const Utime spread = saturating_add(
        options_.future_tolerance,
        to_utime_clamped(std::abs(to_seconds(wall)) * options_.max_rate));
    const Utime gap = saturating_sub(utime, c.utime);
    return gap <= spread && gap >= -spread;
  }

  // Adds this rejected measurement to the candidates of one jump; true once enough
  // distinct sensors agree.
  bool confirm(Utime utime, Utime arrival, int sensor) {
    for (int i = 0; i < candidates_; ++i) {
      if (!consistent(candidates_list_[static_cast<std::size_t>(i)], utime, arrival)) {
        candidates_ = 0;  // a different story: start over from this one
        break;
      }
      if (candidates_list_[static_cast<std::size_t>(i)].sensor == sensor) return false;
    }
    candidates_list_[static_cast<std::size_t>(candidates_++)] = Candidate{utime, arrival, sensor};
    if (candidates_ < options_.confirmations) return false;
    candidates_ = 0;
    return true;
  }

  DataClockOptions options_;
  bool started_ = false;
  Utime now_ = 0, now_arrival_ = 0;
  std::int64_t jumps_ = 0;
  std::array<Candidate, kMaxConfirmations> candidates_list_{};
  int candidates_ = 0;
};

}  // namespace kfloc::estimator

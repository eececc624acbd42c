#pragma once
// Time. Measurement times are microseconds on the simulated clock (utime); the
// simulator is the clock of the whole system and paces it against the wall clock
// with a speed factor, so one --speed runs everything faster or slower.

#include <cstdint>
#include <limits>

namespace kfloc {

using Utime = std::int64_t;  // microseconds

// The measurement times kfloc accepts: [0, kMaxUtime]. 2^62 us is 146,000 years, far past
// any epoch-microsecond clock, and leaves headroom so that sums and differences of two
// valid times (or a valid time and a configured interval) cannot overflow int64.
constexpr Utime kMaxUtime = Utime{1} << 62;
constexpr bool valid_utime(Utime t) { return t >= 0 && t <= kMaxUtime; }

// a + b and a - b clamped to the int64 range instead of overflowing (undefined behaviour):
// for time arithmetic on values taken from messages.
constexpr Utime saturating_add(Utime a, Utime b) {
  if (b > 0 && a > std::numeric_limits<Utime>::max() - b) return std::numeric_limits<Utime>::max();
  if (b < 0 && a < std::numeric_limits<Utime>::min() - b) return std::numeric_limits<Utime>::min();
  return a + b;
}
constexpr Utime saturating_sub(Utime a, Utime b) {
  if (b < 0 && a > std::numeric_limits<Utime>::max() + b) return std::numeric_limits<Utime>::max();
  if (b > 0 && a < std::numeric_limits<Utime>::min() + b) return std::numeric_limits<Utime>::min();
  return a - b;
}

constexpr double to_seconds(Utime t) { return static_cast<double>(t) * 1e-6; }
constexpr Utime to_utime(double seconds) {
  return static_cast<Utime>(seconds * 1e6 + (seconds >= 0 ? 0.5 : -0.5));
}
// The period of a rate in Hz, us; 0 for a rate of 0 (off).
constexpr Utime period_of(double rate_hz) { return rate_hz > 0 ? to_utime(1.0 / rate_hz) : 0; }
// to_utime() for any double: clamped to [-kMaxUtime, kMaxUtime], NaN to 0 (a cast of an
// out-of-range double to int64 is undefined behaviour).
constexpr Utime to_utime_clamped(double seconds) {
  if (!(seconds == seconds)) return 0;
  if (seconds >= to_seconds(kMaxUtime)) return kMaxUtime;
  if (seconds <= -to_seconds(kMaxUtime)) return -kMaxUtime;
  return to_utime(seconds);
}

// Microseconds since the Unix epoch, CLOCK_REALTIME.
Utime wall_utime();
// Microseconds, CLOCK_MONOTONIC (for intervals and pacing).
Utime monotonic_utime();

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Utime now() const = 0;
};

// Real time.
class WallClock final : public Clock {
 public:
  Utime now() const override { return wall_utime(); }
};

// Simulated time driven by the wall clock: sim = start + speed * (monotonic - t0).
// speed <= 0 means "as fast as possible": pacing is off and now() is set explicitly.
class PacedClock final : public Clock {
 public:
  PacedClock(Utime sim_start, double speed);
  Utime now() const override;
  double speed() const { return speed_; }
  // Sleeps until the simulated clock reaches `sim_time` (returns at once when unpaced
  // or on a shutdown request).
  void sleep_until(Utime sim_time) const;

 private:
  Utime sim_start_;
  Utime mono_start_;
  double speed_;
};

// Simulated time as last heard from the simulator (SIM_TRUTH): drivers and the
// estimator follow it instead of the wall clock.
class FollowedClock final : public Clock {
 public:
  Utime now() const override { return now_; }
  void advance_to(Utime t) {
    if (t > now_) now_ = t;
  }

 private:
  Utime now_ = 0;
};

}  // namespace kfloc

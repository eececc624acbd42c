#pragma once
// Time. Measurement times are microseconds on the simulated clock (utime); the
// simulator is the clock of the whole system and paces it against the wall clock
// with a speed factor, so one --speed runs everything faster or slower.

#include <cstdint>

namespace kfloc {

using Utime = std::int64_t;  // microseconds

constexpr double to_seconds(Utime t) { return static_cast<double>(t) * 1e-6; }
constexpr Utime to_utime(double seconds) {
  return static_cast<Utime>(seconds * 1e6 + (seconds >= 0 ? 0.5 : -0.5));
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

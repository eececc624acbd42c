#include "kfloc/common/clock.hpp"

#include <time.h>

#include <cerrno>

#include "kfloc/common/shutdown.hpp"

namespace kfloc {
namespace {
Utime read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<Utime>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
}  // namespace

Utime wall_utime() { return read_clock(CLOCK_REALTIME); }
Utime monotonic_utime() { return read_clock(CLOCK_MONOTONIC); }

PacedClock::PacedClock(Utime sim_start, double speed)
    : sim_start_(sim_start), mono_start_(monotonic_utime()), speed_(speed) {}

Utime PacedClock::now() const {
  if (speed_ <= 0.0) return sim_start_;
  return sim_start_ +
         static_cast<Utime>(static_cast<double>(monotonic_utime() - mono_start_) * speed_);
}

void PacedClock::sleep_until(Utime sim_time) const {
  if (speed_ <= 0.0) return;
  const Utime mono_target =
      mono_start_ + static_cast<Utime>(static_cast<double>(sim_time - sim_start_) / speed_);
  timespec ts{};
  ts.tv_sec = mono_target / 1000000;
  ts.tv_nsec = (mono_target % 1000000) * 1000;
  // Absolute sleep: no drift accumulates over a long run.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (shutdown_requested()) return;
  }
}

}  // namespace kfloc

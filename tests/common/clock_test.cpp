#include <gtest/gtest.h>

#include "kfloc/common/clock.hpp"

namespace kfloc {
namespace {

TEST(Clock, SecondsAndUtimeRoundTrip) {
  EXPECT_EQ(to_utime(1.5), 1500000);
  EXPECT_EQ(to_utime(-0.0000015), -2);
  EXPECT_DOUBLE_EQ(to_seconds(2500000), 2.5);
}

TEST(Clock, FollowedClockNeverGoesBack) {
  FollowedClock clock;
  clock.advance_to(100);
  clock.advance_to(50);
  EXPECT_EQ(clock.now(), 100);
}

TEST(Clock, UnpacedClockDoesNotSleep) {
  const PacedClock clock(1000, 0.0);
  const Utime before = monotonic_utime();
  clock.sleep_until(3600 * 1000000LL);  // an hour of simulated time
  EXPECT_LT(monotonic_utime() - before, 1000000);
  EXPECT_EQ(clock.now(), 1000);
}

TEST(Clock, PacedClockAdvancesWithSpeed) {
  // 2 s of simulated time at speed 100 is 20 ms of wall time. Not a speed test: the bounds
  // only tell a clock that applies the speed factor from one that ignores it (2 s) or
  // does not sleep at all (< 20 ms), with 50x slack for a loaded machine above.
  const PacedClock clock(0, 100.0);
  const Utime before = monotonic_utime();
  clock.sleep_until(2000000);
  const Utime waited = monotonic_utime() - before;
  EXPECT_GE(clock.now(), 2000000);
  EXPECT_GE(waited, 19000);
  EXPECT_LT(waited, 1000000);
}

}  // namespace
}  // namespace kfloc

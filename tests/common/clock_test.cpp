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
  // Not a timing test: only that the clock moves forward and sleep_until reaches its target.
  const PacedClock clock(0, 100.0);
  clock.sleep_until(200000);  // 0.2 s simulated = 2 ms wall
  EXPECT_GE(clock.now(), 200000);
}

}  // namespace
}  // namespace kfloc

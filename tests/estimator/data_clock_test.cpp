// The estimator's clock: what it accepts, what it rejects, and when it believes a jump.
#include <gtest/gtest.h>

#include <limits>

#include "kfloc/estimator/data_clock.hpp"

namespace kfloc::estimator {
namespace {

using Verdict = DataClock::Verdict;

DataClock started_at(Utime t, Utime arrival = 0) {
  DataClock c;
  c.accept(t, arrival);
  return c;
}

TEST(DataClock, AcceptsUpToTheToleranceAheadAndRejectsBeyond) {
  DataClock c = started_at(10000000);
  const Utime tol = c.options().future_tolerance;
  EXPECT_EQ(c.judge(10000000 + tol, 0, 1), Verdict::Accept);
  EXPECT_EQ(c.judge(10000000 + tol + 1, 0, 1), Verdict::Future);
  EXPECT_EQ(c.judge(kMaxUtime, 0, 1), Verdict::Future);
  // Behind now is late for the engine to judge, not the clock's concern, up to jump_behind.
  EXPECT_EQ(c.judge(10000000 - c.options().jump_behind, 0, 1), Verdict::Accept);
  EXPECT_EQ(c.judge(10000000 - c.options().jump_behind - 1, 0, 1), Verdict::FarBehind);
  EXPECT_EQ(c.judge(0, 0, 1), Verdict::FarBehind);
}

// Wall time that passed since now was set lets data time advance at the fastest rate.
TEST(DataClock, WallTimeSinceNowWidensTheAllowanceAtTheMaximumRate) {
  DataClock c = started_at(10000000, 5000000);
  const Utime tol = c.options().future_tolerance;
  const double rate = c.options().max_rate;
  const Utime one_s_later = 5000000 + 1000000;
  const Utime allowed = tol + static_cast<Utime>(rate * 1e6);
  EXPECT_EQ(c.judge(10000000 + allowed, one_s_later, 1), Verdict::Accept);
  EXPECT_EQ(c.judge(10000000 + allowed + 1, one_s_later, 1), Verdict::Future);
  // An arrival time that goes backwards gives no allowance.
  EXPECT_EQ(c.judge(10000000 + tol + 1, 0, 1), Verdict::Future);
}

// One sensor that keeps sending a wrong time never moves the clock.
TEST(DataClock, OneSensorRepeatingItselfCannotConfirmAJump) {
  DataClock c = started_at(10000000);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(c.judge(1000000000000 + i, 0, 4), Verdict::Future);
  }
  EXPECT_EQ(c.jumps(), 0);
}

// Three different sensors agreeing, with nothing accepted in between: a real jump.
TEST(DataClock, ThreeSensorsAgreeingConfirmAJumpForwardOrBack) {
  for (const Utime to : {Utime{900000000}, Utime{1000}}) {
    DataClock c = started_at(100000000);
    EXPECT_NE(c.judge(to, 0, 1), Verdict::Jump);
    EXPECT_NE(c.judge(to + 1000, 0, 2), Verdict::Jump);
    EXPECT_NE(c.judge(to + 2000, 0, 2), Verdict::Jump) << "the same sensor again";
    EXPECT_EQ(c.judge(to + 3000, 0, 3), Verdict::Jump);
    c.restart(to + 3000, 0);
    EXPECT_EQ(c.now(), to + 3000);
    EXPECT_EQ(c.jumps(), 1);
    EXPECT_EQ(c.judge(to + 4000, 0, 1), Verdict::Accept);
  }
}

// An accepted measurement between the rejections says the clock is fine: start over.
TEST(DataClock, AnAcceptedMeasurementClearsTheCandidates) {
  DataClock c = started_at(100000000);
  EXPECT_EQ(c.judge(900000000, 0, 1), Verdict::Future);
  EXPECT_EQ(c.judge(900000000, 0, 2), Verdict::Future);
  ASSERT_EQ(c.judge(100010000, 0, 0), Verdict::Accept);
  c.accept(100010000, 0);
  EXPECT_EQ(c.judge(900000000, 0, 3), Verdict::Future);
  EXPECT_EQ(c.jumps(), 0);
}

// Rejections that disagree with each other are not one jump.
TEST(DataClock, InconsistentRejectionsDoNotConfirm) {
  DataClock c = started_at(100000000);
  EXPECT_EQ(c.judge(900000000, 0, 1), Verdict::Future);
  EXPECT_EQ(c.judge(500000000, 0, 2), Verdict::Future);
  EXPECT_EQ(c.judge(900000000, 0, 3), Verdict::Future);
  EXPECT_EQ(c.jumps(), 0);
}

// Any valid time and any arrival, however extreme, is judged without overflow (the
// sanitizer build checks the arithmetic).
TEST(DataClock, ExtremeTimesAndArrivalsAreJudgedWithoutOverflow) {
  constexpr Utime kMin = std::numeric_limits<Utime>::min();
  constexpr Utime kMax = std::numeric_limits<Utime>::max();
  for (const Utime now : {Utime{0}, kMaxUtime}) {
    for (const Utime arrival : {kMin, Utime{0}, kMax}) {
      DataClock c = started_at(now, arrival);
      for (const Utime t : {Utime{0}, kMaxUtime / 2, kMaxUtime}) {
        for (const Utime a : {kMin, Utime{0}, kMax}) {
          const Verdict v = c.judge(t, a, 1);
          EXPECT_TRUE(v == Verdict::Accept || v == Verdict::Future || v == Verdict::FarBehind);
        }
      }
    }
  }
}

TEST(TimeArithmetic, SaturatesInsteadOfOverflowing) {
  constexpr Utime kMin = std::numeric_limits<Utime>::min();
  constexpr Utime kMax = std::numeric_limits<Utime>::max();
  EXPECT_EQ(saturating_add(kMax, 1), kMax);
  EXPECT_EQ(saturating_add(kMin, -1), kMin);
  EXPECT_EQ(saturating_sub(kMin, 1), kMin);
  EXPECT_EQ(saturating_sub(kMax, -1), kMax);
  EXPECT_EQ(saturating_sub(0, kMin), kMax);
  EXPECT_EQ(saturating_add(5, -7), -2);
  EXPECT_EQ(to_utime_clamped(1e300), kMaxUtime);
  EXPECT_EQ(to_utime_clamped(-1e300), -kMaxUtime);
  EXPECT_EQ(to_utime_clamped(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(to_utime_clamped(1.5), 1500000);
  EXPECT_FALSE(valid_utime(-1));
  EXPECT_FALSE(valid_utime(kMaxUtime + 1));
  EXPECT_TRUE(valid_utime(kMaxUtime));
}

}  // namespace
}  // namespace kfloc::estimator

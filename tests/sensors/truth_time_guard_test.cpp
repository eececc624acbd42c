// The driver's guard on the truth stream's time (TruthTimeGuard).
#include <gtest/gtest.h>

#include <limits>

#include "kfloc/sensors/truth_time_guard.hpp"

using kfloc::Utime;
using kfloc::sensors::TruthTimeGuard;
using Verdict = TruthTimeGuard::Verdict;

TEST(TruthTimeGuard, AcceptsTheStreamAndRejectsOneMessageFarAhead) {
  TruthTimeGuard g;
  for (Utime t = 0; t < 1000000; t += 10000) EXPECT_EQ(g.judge(t), Verdict::Accept);
  EXPECT_EQ(g.judge(1000000000000), Verdict::Reject);
  EXPECT_EQ(g.judge(std::numeric_limits<Utime>::max()), Verdict::Reject);
  EXPECT_EQ(g.judge(std::numeric_limits<Utime>::min()), Verdict::Reject);
  EXPECT_EQ(g.judge(1000000), Verdict::Accept);
  // A gap of lost packets up to max_jump is a gap, not a jump.
  EXPECT_EQ(g.judge(2900000), Verdict::Accept);
  EXPECT_EQ(g.rejected(), 1);
}

// A simulator that started again later: three messages in a row agree, then it is taken.
TEST(TruthTimeGuard, AJumpThatTheStreamConfirmsRestarts) {
  TruthTimeGuard g;
  EXPECT_EQ(g.judge(5000000), Verdict::Accept);
  EXPECT_EQ(g.judge(100000000), Verdict::Reject);
  EXPECT_EQ(g.judge(100010000), Verdict::Reject);
  EXPECT_EQ(g.judge(100020000), Verdict::Restart);
  EXPECT_EQ(g.judge(100030000), Verdict::Accept);
  // Back by more than a second: restarted at an earlier time.
  EXPECT_EQ(g.judge(0), Verdict::Restart);
  EXPECT_EQ(g.judge(10000), Verdict::Accept);
}

// Bad messages interleaved with the good stream never confirm each other.
TEST(TruthTimeGuard, InterleavedBadTimesDoNotConfirm) {
  TruthTimeGuard g;
  Utime t = 0;
  for (int i = 0; i < 100; ++i, t += 10000) {
    EXPECT_EQ(g.judge(t), Verdict::Accept);
    EXPECT_EQ(g.judge(1000000000000 + i), Verdict::Reject);
  }
}

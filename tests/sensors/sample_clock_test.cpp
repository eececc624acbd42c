// Sample instants (thesis Table 2.3): t[i+1] = t[i] + dt + n_t, n_t ~ N(0, sigma_t).
#include <gtest/gtest.h>

#include "kfloc/common/clock.hpp"
#include "kfloc/sensors/sample_clock.hpp"
#include "stats.hpp"

using namespace kfloc::sensors;
using namespace kfloc::test;

TEST(SampleClock, IntervalsHaveTheNominalMeanAndTheJitterSigma) {
  const double dt = 0.1, sigma = 0.002;
  SampleClock clock(dt, sigma, 99);
  const std::size_t n = 100000;
  std::vector<double> intervals;
  double last = clock.next();
  EXPECT_EQ(clock.index(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = clock.next();
    intervals.push_back(t - last);
    last = t;
  }
  EXPECT_NEAR(mean(intervals), dt, mean_tolerance(sigma, n));
  EXPECT_NEAR(std::sqrt(variance(intervals)), sigma,
              kZ * sigma / std::sqrt(2.0 * static_cast<double>(n - 1)));  // se of a sigma
}

TEST(SampleClock, NoDriftOfTheNominalPeriod) {
  // Without jitter the instants sit on the nominal grid, to the microsecond, however
  // long the run: the nominal part is i * dt, never a rounded running sum.
  SampleClock clock(0.01, 0.0, 1);
  for (std::int64_t i = 0; i < 1000000; ++i) {
    const double t = clock.next();
    ASSERT_EQ(kfloc::to_utime(t), (i + 1) * 10000) << i;
  }
}

TEST(SampleClock, JitterAccumulatesAsARandomWalkAroundTheGrid) {
  // t[i] - (i + 1) dt is the sum of i + 1 independent jitters: variance (i + 1) sigma^2.
  const double dt = 0.2, sigma = 0.004;
  const std::size_t runs = 4000, steps = 100;
  std::vector<double> offset;
  for (std::size_t r = 0; r < runs; ++r) {
    SampleClock clock(dt, sigma, 1000 + r);
    double t = 0.0;
    for (std::size_t i = 0; i < steps; ++i) t = clock.next();
    offset.push_back(t - static_cast<double>(steps) * dt);
  }
  const double var = static_cast<double>(steps) * sigma * sigma;
  EXPECT_NEAR(mean(offset), 0.0, mean_tolerance(std::sqrt(var), runs));
  EXPECT_NEAR(variance(offset), var, variance_tolerance(var, runs));
}

TEST(SampleClock, InstantsStrictlyIncreaseAndAreReproducible) {
  SampleClock a(0.01, 0.001, 5), b(0.01, 0.001, 5), c(0.01, 0.001, 6);
  double last = 0.0;
  bool differs = false;
  for (int i = 0; i < 10000; ++i) {
    const double ta = a.next();
    EXPECT_GT(ta, last);
    last = ta;
    EXPECT_EQ(ta, b.next());
    differs = differs || ta != c.next();
  }
  EXPECT_TRUE(differs);
}

// Status: due at its ticks of the data clock and at once when a sensor turns stale or
// recovers; health INITIALIZING until the position has converged, DEGRADED while a sensor is
// stale, OK otherwise; each sensor's counts as counted.
#include <gtest/gtest.h>

#include "fake_core.hpp"
#include "kfloc/estimator/status_reporter.hpp"

using namespace kfloc;
using namespace kfloc::estimator;
using kfloc::estimator::testing::FakeCore;
using kfloc::estimator::testing::sensor_spec;

namespace {
constexpr Utime kMs = 1000;

struct Fixture {
  FakeCore core{{sensor_spec("dvl", SensorKind::Velocity, 1.0),
                 sensor_spec("depth", SensorKind::Depth, 1.0)}};
  InputCounters counters{2};
  StatusReporter status{core, counters, StatusOptions{"ekf", 2.0, 0.25}};

  void accept(int sensor, Utime now) {
    core.newest_ = now;
    Measurement m;
    m.sensor = sensor;
    m.utime = now;
    status.accepted(m);
  }
  void fuse(int sensor, double position_variance) {
    UpdateRecord r;
    r.sensor = sensor;
    r.result = FuseResult::Fused;
    r.utime = core.newest_;
    r.nz = 1;
    r.innovation[0] = 0.2;
    r.innovation_covariance(0, 0) = 0.04;
    r.nis = 1.0;
    r.gate = 4.0;
    Estimate e;
    e.position_covariance = Eigen::Matrix3d::Identity() * position_variance;
    counters.processed(r);
    status.processed(r, &e);
  }
  bool due_then_report() {
    const bool due = status.due();
    if (due) status.reported();
    return due;
  }
};
}  // namespace

TEST(StatusReporter, NothingIsDueBeforeTheFirstAcceptedMeasurement) {
  Fixture f;
  EXPECT_FALSE(f.status.due());
  const auto msg = f.status.status(0);
  EXPECT_EQ(+msg.health, +estimator_status_t::HEALTH_INITIALIZING);
  ASSERT_EQ(msg.num_sensors, 2);
  EXPECT_TRUE(msg.sensors[0].stale);
}

TEST(StatusReporter, DueAtItsTicksAndAtOnceWhenASensorTurnsStaleOrRecovers) {
  Fixture f;
  f.core.newest_ = 100 * kMs;
  EXPECT_FALSE(f.due_then_report());  // both stale as reported at start: no change, no tick
  f.accept(0, 100 * kMs);             // the DVL is heard: a recovery
  EXPECT_TRUE(f.due_then_report());
  f.core.newest_ = 300 * kMs;
  EXPECT_FALSE(f.due_then_report());
  f.core.newest_ = 500 * kMs;  // the 2 Hz tick
  EXPECT_TRUE(f.due_then_report());
  f.core.newest_ = 900 * kMs;
  EXPECT_FALSE(f.due_then_report());
  f.core.newest_ = 1101 * kMs;  // the DVL silent for more than 1 s: stale, between ticks
  EXPECT_TRUE(f.due_then_report());
  EXPECT_TRUE(f.status.status(0).sensors[0].stale);
  f.core.newest_ = 1200 * kMs;
  EXPECT_FALSE(f.due_then_report());
}

TEST(StatusReporter, HealthFollowsInitialisationConvergenceAndStaleness) {
  Fixture f;
  f.accept(0, 100 * kMs);
  EXPECT_EQ(f.status.status(0).message, "waiting for data to initialise");
  f.core.initialized_ = true;
  EXPECT_TRUE(f.status.due());  // initialisation is a change
  auto msg = f.status.status(0);
  EXPECT_EQ(+msg.health, +estimator_status_t::HEALTH_INITIALIZING);
  EXPECT_EQ(msg.message, "converging: no update fused since initialisation");
  f.fuse(0, 1.0);  // sigma sqrt(3) m: not converged
  msg = f.status.status(0);
  EXPECT_EQ(+msg.health, +estimator_status_t::HEALTH_INITIALIZING);
  EXPECT_EQ(msg.message, "converging: position sigma 1.732 m");
  f.fuse(0, 0.01);  // sigma 0.17 m: converged; the depth sensor not heard yet, but within
                    // its 1 s timeout of the first accepted measurement
  msg = f.status.status(0);
  EXPECT_EQ(+msg.health, +estimator_status_t::HEALTH_OK);
  EXPECT_EQ(msg.message, "ok");
  f.accept(0, 1101 * kMs);  // the DVL heard again, the depth sensor still never: stale
  msg = f.status.status(0);
  EXPECT_EQ(+msg.health, +estimator_status_t::HEALTH_DEGRADED);
  EXPECT_EQ(msg.message, "stale: depth");
  f.accept(1, 1150 * kMs);
  msg = f.status.status(4);
  EXPECT_EQ(+msg.health, +estimator_status_t::HEALTH_OK);
  EXPECT_EQ(msg.seq, 4);
  const auto& dvl = msg.sensors[0];
  EXPECT_EQ(dvl.sensor, "dvl");
  EXPECT_EQ(dvl.fused_count, 2);
  EXPECT_TRUE(dvl.fused);
  EXPECT_DOUBLE_EQ(dvl.test_ratio, 0.25);
  ASSERT_EQ(dvl.nz, 1);
  EXPECT_DOUBLE_EQ(dvl.innovation[0], 0.2);
  EXPECT_DOUBLE_EQ(dvl.innovation_variance[0], 0.04);
  EXPECT_EQ(dvl.last_fused_utime, 100 * kMs);
  // A reset of the filter leaves the position unknown again.
  UpdateRecord init;
  init.sensor = 1;
  init.result = FuseResult::Initialising;
  f.status.processed(init, nullptr);
  EXPECT_EQ(+f.status.status(0).health, +estimator_status_t::HEALTH_INITIALIZING);
}

// A sensor not heard yet is silent since the first accepted measurement (of any sensor), so
// a slow sensor is not reported stale at the start of a run, only after its timeout.
TEST(StatusReporter, ASensorNotHeardYetTurnsStaleAtItsTimeoutAfterTheFirstInput) {
  Fixture f;
  f.accept(0, 5000 * kMs);  // the first input: the DVL
  EXPECT_FALSE(f.status.status(0).sensors[1].stale);
  f.accept(0, 6000 * kMs);  // 1 s of silence: the timeout, not past it
  EXPECT_FALSE(f.status.status(0).sensors[1].stale);
  f.accept(0, 6001 * kMs);
  EXPECT_TRUE(f.status.status(0).sensors[1].stale);
  EXPECT_FALSE(f.status.status(0).sensors[0].stale);
}

TEST(StatusReporter, ANewTimeBaseForgetsFreshnessAndConvergence) {
  Fixture f;
  f.core.initialized_ = true;
  f.accept(0, 100 * kMs);
  f.accept(1, 100 * kMs);
  f.fuse(0, 0.01);
  EXPECT_EQ(+f.status.status(0).health, +estimator_status_t::HEALTH_OK);
  f.status.new_time_base();
  const auto msg = f.status.status(0);
  EXPECT_EQ(+msg.health, +estimator_status_t::HEALTH_INITIALIZING);
  EXPECT_TRUE(msg.sensors[0].stale);
  EXPECT_TRUE(msg.sensors[1].stale);
  // The new time base's first input starts the silence of the sensors not heard in it.
  f.accept(0, 90000 * kMs);
  EXPECT_FALSE(f.status.status(0).sensors[1].stale);
  f.accept(0, 91001 * kMs);
  EXPECT_TRUE(f.status.status(0).sensors[1].stale);
}

// The indoor sensors: LRF visibility (field of view, range limits, line of sight), range
// noise growing with distance, the full range-bearing covariance, miss and false
// detection rates, id handling; wheel odometry noise statistics (wheel-travel covariance
// with its off-diagonal term, radius scale errors, track error, slip rate, encoder ticks
// that do not accumulate), message intervals with dropouts; byte-identical indoor batch
// logs. Tolerances: kZ = 5 standard errors of the sample size used (stats.hpp).
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "kfloc/scenario/diff_drive_robot.hpp"
#include "kfloc/scenario/rotation.hpp"
#include "kfloc/scenario/scenario.hpp"
#include "kfloc/sensors/batch_generator.hpp"
#include "kfloc/sensors/lrf.hpp"
#include "kfloc/sensors/sensor_sampler.hpp"
#include "kfloc/sensors/wheel_odometry.hpp"
#include "stats.hpp"

using namespace kfloc;
using namespace kfloc::scenario;
using namespace kfloc::sensors;
using kfloc::test::kZ;

namespace {
constexpr double kDeg = M_PI / 180.0;

std::string source_dir() {
  const char* dir = std::getenv("KFLOC_SOURCE_DIR");
  return dir != nullptr ? dir : KFLOC_TEST_SOURCE_DIR;
}

// An open floor with landmarks at the given (x, y) and the robot at the origin region.
scenario::FloorPlan open_floor(const std::vector<scenario::Vec2>& points,
                          const std::vector<scenario::Segment>& walls = {}) {
  scenario::FloorPlan plan;
  plan.size = {200, 200};
  plan.walls = walls;
  int id = 1;
  for (const auto& p : points) plan.landmarks.push_back({id++, p, "reflector"});
  return plan;
}

scenario::TruthState pose(double x, double y, double theta, double v = 0.0, double omega = 0.0) {
  scenario::TruthState s;
  s.position = {x, y, 0};
  s.attitude = {0, 0, theta};
  s.velocity_world = {v * std::cos(theta), v * std::sin(theta), 0};
  s.velocity_body = {v, 0, 0};
  s.angular_rate = {0, 0, omega};
  return s;
}

SensorParams lrf_params() {
  SensorParams p = default_params("lrf");
  p.period = 0.2;
  p.lrf.fov = 270 * kDeg;
  p.lrf.min_range = 0.5;
  p.lrf.max_range = 30;
  p.lrf.range_sigma = 0.02;
  p.lrf.range_slope = 0.01;
  p.lrf.bearing_sigma = 0.5 * kDeg;
  p.lrf.correlation = 0.3;
  return p;
}

double sample_sd(const std::vector<double>& x) { return std::sqrt(test::variance(x)); }
}  // namespace

TEST(LrfVisibility, FieldOfViewAndRangeLimits) {
  LrfParams lrf = lrf_params().lrf;
  // Bearings 134 and 136 deg (fov 270: |b| <= 135), and ranges 0.4, 29.9, 30.1 ahead.
  const auto plan = open_floor({{10 * std::cos(134 * kDeg), 10 * std::sin(134 * kDeg)},
                                {10 * std::cos(-136 * kDeg), 10 * std::sin(-136 * kDeg)},
                                {0.4, 0},
                                {29.9, 0},
                                {30.1, 0}});
  const auto seen = visible_landmarks(plan, lrf, {0, 0}, 0.0);
  std::vector<int> ids;
  for (const auto& s : seen) ids.push_back(s.id);
  EXPECT_EQ(ids, (std::vector<int>{1, 4}));
  EXPECT_NEAR(seen[0].bearing, 134 * kDeg, 1e-12);
  EXPECT_NEAR(seen[1].range, 29.9, 1e-12);
  // Turning the robot by 90 deg: landmark 1 now at 44 deg, landmark 4 at -90 deg; the
  // one at -136 deg moves to -226 = +134 deg, inside.
  const auto turned = visible_landmarks(plan, lrf, {0, 0}, 90 * kDeg);
  ids.clear();
  for (const auto& s : turned) ids.push_back(s.id);
  EXPECT_EQ(ids, (std::vector<int>{1, 2, 4}));
  for (const auto& s : turned) EXPECT_LE(std::fabs(s.bearing), 135 * kDeg);
}

TEST(LrfVisibility, WallsHideLandmarksAndBearingsAreCounterClockwise) {
  const LrfParams lrf = lrf_params().lrf;
  const auto plan = open_floor({{5, 5}, {5, -5}}, {{{3, -10}, {3, -1}}});  // wall hides (5, -5)
  const auto seen = visible_landmarks(plan, lrf, {0, 0}, 0.0);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].id, 1);
  EXPECT_NEAR(seen[0].bearing, 45 * kDeg, 1e-12);  // left of forward: positive
  EXPECT_NEAR(seen[0].range, std::sqrt(50.0), 1e-12);
}

TEST(LrfNoise, RangeSigmaGrowsWithDistanceWithFullRangeBearingCovariance) {
  const SensorParams p = lrf_params();
  const std::vector<double> distances{2.0, 10.0, 25.0};
  std::vector<scenario::Vec2> points;
  for (double d : distances) points.emplace_back(d, 0.0);  // all at bearing 0
  // Spread in bearing so the scan order identifies them: 0, +60, -60 deg.
  points[1] = {10 * std::cos(60 * kDeg), 10 * std::sin(60 * kDeg)};
  points[2] = {25 * std::cos(-60 * kDeg), 25 * std::sin(-60 * kDeg)};
  LrfSource lrf(p, open_floor(points), 42);
  const int n = 4000;
  std::vector<std::vector<double>> er(3), eb(3);
  std::vector<double> product(3, 0.0);
  for (int k = 0; k < n; ++k) {
    Measurement m;
    lrf.measure(k * 0.2, pose(0, 0, 0), m);
    ASSERT_EQ(m.landmark_ids.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      const int id = m.landmark_ids[i];
      er[id - 1].push_back(m.noise.error[2 * i]);
      eb[id - 1].push_back(m.noise.error[2 * i + 1]);
    }
  }
  for (size_t j = 0; j < 3; ++j) {
    const double sr = p.lrf.range_sigma + p.lrf.range_slope * distances[j];
    const double sb = p.lrf.bearing_sigma;
    // sd of a sample sd: sigma / sqrt(2 (N - 1)).
    EXPECT_NEAR(sample_sd(er[j]), sr, kZ * sr / std::sqrt(2.0 * (n - 1))) << distances[j];
    EXPECT_NEAR(sample_sd(eb[j]), sb, kZ * sb / std::sqrt(2.0 * (n - 1))) << distances[j];
    EXPECT_NEAR(test::mean(er[j]), 0.0, test::mean_tolerance(sr, n));
    double c = 0.0;
    for (int k = 0; k < n; ++k) c += er[j][k] * eb[j][k];
    const double rho = c / n / (sample_sd(er[j]) * sample_sd(eb[j]));
    // Standard error of a correlation coefficient: (1 - rho^2) / sqrt(N).
    EXPECT_NEAR(rho, p.lrf.correlation, kZ * (1 - 0.09) / std::sqrt(n));
  }
  // The growth itself: sd at 25 m over sd at 2 m is (0.02 + 0.25) / (0.02 + 0.02).
  EXPECT_GT(sample_sd(er[2]) / sample_sd(er[0]), 5.0);
}

TEST(LrfDetections, MissAndFalseRatesIdsAndScanOrder) {
  SensorParams p = lrf_params();
  p.lrf.miss_probability = 0.1;
  p.lrf.false_rate = 0.5;
  std::vector<scenario::Vec2> points;
  for (int i = 0; i < 8; ++i) {
    const double b = (-120 + 30 * i) * kDeg;
    points.emplace_back(8 * std::cos(b), 8 * std::sin(b));
  }
  LrfSource lrf(p, open_floor(points), 7);
  const int scans = 3000;
  long detected = 0, false_count = 0;
  for (int k = 0; k < scans; ++k) {
    Measurement m;
    lrf.measure(k * 0.2, pose(0, 0, 0), m);
    const auto n = m.landmark_ids.size();
    ASSERT_EQ(m.clean.size(), static_cast<Eigen::Index>(2 * n));
    bool any_false = false;
    for (size_t i = 0; i < n; ++i) {
      const bool is_false = std::isnan(m.clean[2 * i]);
      any_false = any_false || is_false;
      if (is_false) {
        ++false_count;
        EXPECT_EQ(m.landmark_ids[i], -1);  // a false detection never carries an id
        EXPECT_GE(m.noise.measured[2 * i], p.lrf.min_range);
        EXPECT_LE(m.noise.measured[2 * i], p.lrf.max_range);
        EXPECT_LE(std::fabs(m.noise.measured[2 * i + 1]), 0.5 * p.lrf.fov);
      } else {
        ++detected;
        EXPECT_GE(m.landmark_ids[i], 1);
      }
      if (i > 0) {
        EXPECT_LE(m.noise.measured[2 * i - 1], m.noise.measured[2 * i + 1]);  // scan order
      }
    }
    EXPECT_EQ(m.noise.outlier, any_false);
  }
  const long visible = 8L * scans;
  const double miss = 1.0 - static_cast<double>(detected) / visible;
  EXPECT_NEAR(miss, 0.1, test::rate_tolerance(0.1, visible));
  // Poisson: the mean count per scan has standard error sqrt(lambda / N).
  EXPECT_NEAR(static_cast<double>(false_count) / scans, 0.5, kZ * std::sqrt(0.5 / scans));
}

TEST(LrfDetections, UnknownIdsAreAllMinusOne) {
  SensorParams p = lrf_params();
  p.lrf.known_ids = false;
  LrfSource lrf(p, open_floor({{5, 0}, {0, 5}}), 3);
  Measurement m;
  lrf.measure(0.2, pose(0, 0, 0), m);
  ASSERT_EQ(m.landmark_ids.size(), 2u);
  for (int id : m.landmark_ids) EXPECT_EQ(id, -1);
  EXPECT_NEAR(m.clean[0], 5.0, 1e-12);  // the annotation still knows the truth
}

namespace {
// Drives WheelOdometrySource with a constant (v, omega) truth at 100 Hz and measures it
// at 50 Hz; returns every measurement.
std::vector<Measurement> odometry_run(const SensorParams& p, double v, double omega, int n) {
  WheelOdometrySource odo(p, 11);
  std::vector<Measurement> out;
  for (int k = 0; k <= 2 * n; ++k) {
    const double t = 0.01 * k;
    scenario::TruthState s = pose(0, 0, 0, v, omega);
    s.utime = to_utime(t);
    odo.on_truth(s);
    if (k > 0 && k % 2 == 0) {
      Measurement m;
      odo.measure(t, s, m);
      out.push_back(m);
    }
  }
  return out;
}

SensorParams odometry_params() {
  SensorParams p = default_params("odometry");
  p.period = 0.02;
  p.odometry.wheel_radius = 0.1;
  p.odometry.track = 0.5;
  p.odometry.k = {0.01, 0.015};
  p.odometry.correlation = 0.4;
  return p;
}
}  // namespace

TEST(WheelOdometry, WheelTravelCovarianceHasTheDesignedOffDiagonalTerm) {
  const SensorParams p = odometry_params();
  const int n = 20000;
  const auto ms = odometry_run(p, 0.8, 0.0, n);
  Eigen::MatrixXd e(n, 2);
  for (int i = 0; i < n; ++i) {
    ASSERT_NEAR(ms[i].clean[0], 0.8 * 0.02, 1e-12);
    ASSERT_NEAR(ms[i].interval, 0.02, 1e-12);
    e.row(i) = ms[i].noise.error.transpose();
  }
  // Designed: Var n_w = k_w^2 |d|, Cov = rho k_l k_r |d| at d = 0.016 m on both wheels.
  const double d = 0.016;
  Eigen::Matrix2d designed;
  designed << 1e-4 * d, 0.4 * 0.01 * 0.015 * d, 0.4 * 0.01 * 0.015 * d, 2.25e-4 * d;
  const Eigen::MatrixXd c = test::covariance(e);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(c(i, i), designed(i, i), test::variance_tolerance(designed(i, i), n)) << i;
  }
  // Standard error of a sample covariance: sqrt((s_ll s_rr + s_lr^2) / N).
  const double se = std::sqrt((designed(0, 0) * designed(1, 1) + designed(0, 1) * designed(0, 1)) / n);
  EXPECT_NEAR(c(0, 1), designed(0, 1), kZ * se);
  EXPECT_GT(c(0, 1), 10 * se);  // clearly non-zero
}

TEST(WheelOdometry, RadiusErrorsScaleTheWheelsAndTrackErrorTheYawRate) {
  SensorParams p = odometry_params();
  p.odometry.k.setZero();
  p.odometry.wheel_radius_error = {0.01, -0.02};
  p.odometry.track_error = 0.05;
  const auto ms = odometry_run(p, 0.5, 0.4, 500);
  for (const auto& m : ms) {
    // Ground travel with the TRUE track b (1 + 0.05).
    const double b = 0.5 * 1.05;
    ASSERT_NEAR(m.clean[0], (0.5 - 0.2 * b) * 0.02, 1e-12);
    ASSERT_NEAR(m.clean[1], (0.5 + 0.2 * b) * 0.02, 1e-12);
    ASSERT_NEAR(m.noise.measured[0], m.clean[0] / 1.01, 1e-12);
    ASSERT_NEAR(m.noise.measured[1], m.clean[1] / 0.98, 1e-12);
    ASSERT_NEAR(m.noise.bias[0], m.noise.error[0], 1e-15);
  }
}

TEST(WheelOdometry, SlipsMoreOftenInTurnsAtTheDesignedRate) {
  SensorParams p = odometry_params();
  p.odometry.slip_probability = 0.01;
  p.odometry.slip_turn_probability = 0.1;
  p.odometry.slip_mean_fraction = 0.05;
  const int n = 20000;
  for (const double omega : {0.0, 0.6}) {
    const auto ms = odometry_run(p, 0.6, omega, n);
    int slips = 0;
    for (const auto& m : ms) slips += m.noise.outlier;
    const double designed = 0.01 + 0.1 * omega;
    EXPECT_NEAR(static_cast<double>(slips) / n, designed, test::rate_tolerance(designed, n))
        << "omega " << omega;
  }
}

TEST(WheelOdometry, EncoderTicksQuantiseWithoutAccumulating) {
  SensorParams p = odometry_params();
  p.odometry.k.setZero();
  p.odometry.ticks_per_revolution = 1024;
  const double tick = 2 * M_PI * 0.1 / 1024;
  const auto ms = odometry_run(p, 0.3, 0.1, 5000);
  double sum_measured = 0.0, sum_clean = 0.0;
  for (const auto& m : ms) {
    const double ticks = m.noise.measured[0] / tick;
    ASSERT_NEAR(ticks, std::round(ticks), 1e-6);
    sum_measured += m.noise.measured[0];
    sum_clean += m.clean[0];
  }
  // 5000 intervals of rounding would drift by up to 5000 ticks; counted ticks stay within one.
  EXPECT_LE(std::fabs(sum_measured - sum_clean), tick);
}

TEST(WheelOdometry, ThroughTheSamplerAMessageCoversTheTimeSinceThePreviousOne) {
  Scenario s = load_scenario(source_dir() + "/config/indoor.yaml");
  for (auto& sp : s.sensors) {
    if (sp.name == "odometry") sp.dropout_probability = 0.2;
  }
  SensorSampler odo(s, "odometry");
  scenario::DiffDriveRobot robot(s.route, s.robot, s.truth_step);
  std::vector<Measurement> out;
  double ground = 0.0;
  for (int k = 0; k < 6000; ++k) {
    odo.push_truth(robot.state(), out);
    robot.step();
  }
  out.erase(std::remove_if(out.begin(), out.end(),
                           [](const Measurement& m) { return m.outcome != SampleOutcome::Measured; }),
            out.end());
  ASSERT_GT(out.size(), 1000u);
  std::int64_t gaps = 0;
  for (size_t i = 1; i < out.size(); ++i) {
    const double dt = to_seconds(out[i].utime - out[i - 1].utime);
    ASSERT_NEAR(out[i].interval, dt, 1.5e-6);  // us rounding of both instants
    gaps += out[i].seq - out[i - 1].seq - 1;
    ground += out[i].clean.sum() / 2;
  }
  EXPECT_GT(gaps, 0);
  // Only dropouts make gaps: every dropped instant is before the first message, in a gap
  // or after the last one.
  const auto& c = odo.counters();
  EXPECT_EQ(c.no_truth, 0);
  EXPECT_EQ(out.front().seq + gaps + (c.instants - 1 - out.back().seq), c.dropped);
  EXPECT_GT(ground, 10.0);
}

TEST(IndoorBatch, SameSeedGivesByteIdenticalLogsAndAnotherSeedDiffers) {
  Scenario s = load_scenario(source_dir() + "/config/indoor.yaml");
  s.duration = 20.0;
  const std::string a = testing::TempDir() + "indoor_a.lcmlog";
  const std::string b = testing::TempDir() + "indoor_b.lcmlog";
  const std::string c = testing::TempDir() + "indoor_c.lcmlog";
  const BatchResult r = generate_batch_log(s, a);
  generate_batch_log(s, b);
  s.seed = 2;
  generate_batch_log(s, c);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(a), bytes(b));
  EXPECT_NE(bytes(a), bytes(c));
  // 50 Hz odometry and 5 Hz LRF over 20 s (the last samples may still be in flight).
  EXPECT_NEAR(r.per_channel.at("SENSOR_ODOMETRY"), 1000, 2);
  EXPECT_NEAR(r.per_channel.at("SENSOR_LRF"), 100, 1);
  EXPECT_EQ(r.per_channel.at("SIM_NOISE_LRF"), r.per_channel.at("SENSOR_LRF"));
  EXPECT_EQ(r.per_channel.at("SIM_TRUTH"), 2001);
}

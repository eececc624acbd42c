// The indoor estimator end to end on seeded synthetic data (indoor_synthetic.hpp): odometry
// as input, landmark updates between odometry samples, association by id and by nearest
// neighbour, gating of false detections, lost odometry messages, configuration errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/filter/angles.hpp"
#include "indoor_synthetic.hpp"

namespace kfloc::estimator {
namespace {

struct RunResult {
  double rmse = 0.0;        // position, m
  double max_error = 0.0;
  double mean_nees = 0.0;   // full state [x, y, theta], 3 dof
  int samples = 0;
  int fused = 0, rejected_gate = 0, unassociated = 0;
};

// Error statistics of the posteriors after each fused landmark update, after a 10 s warm-up.
class Scorer final : public RecordSink {
 public:
  explicit Scorer(const testing::IndoorDataset& d) : data_(d) {}
  void on_record(const UpdateRecord& r, const Estimate* post) override {
    if (r.result == FuseResult::Fused) ++result.fused;
    if (r.result == FuseResult::RejectedGate) ++result.rejected_gate;
    if (r.result == FuseResult::RejectedUnknownId) ++result.unassociated;
    if (post == nullptr || post->utime < 10000000) return;
    const auto truth = testing::indoor_truth_at(data_, post->utime);
    Eigen::Vector3d e(post->x[0] - truth.x, post->x[1] - truth.y,
                      std::remainder(post->x[2] - truth.theta, 2.0 * filter::kPi));
    const Eigen::Matrix3d P = post->P.topLeftCorner<3, 3>();
    sum_sq_ += e.head<2>().squaredNorm();
    result.max_error = std::max(result.max_error, e.head<2>().norm());
    nees_ += e.dot(P.ldlt().solve(e));
    ++result.samples;
    // The planar position block and the full covariance agree.
    EXPECT_EQ(post->position.z(), 0.0);
    EXPECT_EQ(post->position_covariance(0, 1), P(0, 1));
  }
  RunResult finish() {
    result.rmse = std::sqrt(sum_sq_ / result.samples);
    result.mean_nees = nees_ / result.samples;
    return result;
  }
  RunResult result;

 private:
  const testing::IndoorDataset& data_;
  double sum_sq_ = 0.0, nees_ = 0.0;
};

RunResult run(const std::string& algorithm, const std::string& association,
              const testing::IndoorDataset& data, std::string scenario = "") {
  if (scenario.empty()) scenario = testing::indoor_scenario(association);
  auto core = make_estimator(Config::parse(scenario, "indoor-test-scenario"), algorithm);
  EXPECT_EQ(core->model(), "indoor");
  EXPECT_EQ(core->state_names(), (std::vector<std::string>{"x", "y", "theta"}));
  Scorer scorer(data);
  for (const auto& m : data.measurements) {
    core->push(m, scorer);
  }
  EXPECT_EQ(core->resets(), 0);
  return scorer.finish();
}

class IndoorFuserTest : public ::testing::TestWithParam<std::string> {};

TEST_P(IndoorFuserTest, TracksTheRobotWithKnownIds) {
  const auto data = testing::make_indoor_dataset(120.0, 31);
  const RunResult r = run(GetParam(), "id", data);
  RecordProperty("rmse", std::to_string(r.rmse));
  RecordProperty("max_error", std::to_string(r.max_error));
  RecordProperty("mean_nees", std::to_string(r.mean_nees));
  RecordProperty("rejected_gate", r.rejected_gate);
  ASSERT_GT(r.samples, 2000);
  // Several landmarks per scan at 2..15 m with sigma_r 0.04..0.17 m and 0.5 deg: the pose is
  // held to about a centimetre. The bounds are twice the measured values (EKF and UKF alike:
  // RMSE 0.0099 m, max 0.028 m).
  EXPECT_LT(r.rmse, 0.02) << GetParam();
  EXPECT_LT(r.max_error, 0.06) << GetParam();
  // The data follow the model exactly, so the filter must be consistent: NEES (3 dof)
  // averages near 3. The samples are strongly autocorrelated (a few independent ones per
  // minute), hence the wide interval [1.5, 5]: it catches a variance off by a factor ~1.7.
  EXPECT_GT(r.mean_nees, 1.5) << GetParam();
  EXPECT_LT(r.mean_nees, 5.0) << GetParam();
  // 0.999 gate on consistent data: about 0.1 % of ~6000 updates rejected.
  EXPECT_LT(r.rejected_gate, 30);
}

TEST_P(IndoorFuserTest, NearestNeighbourAssociationWithoutIds) {
  testing::IndoorOptions unknown;
  unknown.known_ids = false;
  const auto with_ids = testing::make_indoor_dataset(120.0, 32);
  const auto without = testing::make_indoor_dataset(120.0, 32, unknown);
  const RunResult a = run(GetParam(), "id", with_ids);
  const RunResult b = run(GetParam(), "nearest", without);
  // Same noise draws (same seed, ids do not consume random numbers): when the association
  // is right every time, the two runs are the same filter.
  EXPECT_NEAR(b.rmse, a.rmse, 1e-9) << GetParam();
  EXPECT_EQ(b.fused, a.fused);
  // In "id" mode, observations without an id cannot be associated: all dropped.
  const RunResult c = run(GetParam(), "id", without);
  EXPECT_EQ(c.fused, 0);
  EXPECT_EQ(c.unassociated, without.observations);
}

TEST_P(IndoorFuserTest, FalseDetectionsAreGatedOut) {
  testing::IndoorOptions clean_opt, dirty_opt;
  clean_opt.known_ids = dirty_opt.known_ids = false;
  dirty_opt.false_rate = 2.0;  // per scan: ~1200 false detections in 120 s
  const auto clean = testing::make_indoor_dataset(120.0, 33, clean_opt);
  const auto dirty = testing::make_indoor_dataset(120.0, 33, dirty_opt);
  ASSERT_GT(dirty.false_detections, 1000);
  const RunResult rc = run(GetParam(), "nearest", clean);
  const RunResult rd = run(GetParam(), "nearest", dirty);
  RecordProperty("false_detections", dirty.false_detections);
  RecordProperty("extra_rejections", rd.rejected_gate - rc.rejected_gate);
  RecordProperty("extra_fused", rd.fused - rc.fused);
  RecordProperty("rmse_clean", std::to_string(rc.rmse));
  RecordProperty("rmse_dirty", std::to_string(rd.rmse));
  // A false detection uniform in the 270 deg x 15 m field of view lands inside the gate of
  // some landmark (an ellipse of a few cm x a few cm..dm) rarely: 6 of 1176 here; allow 3 %.
  const int extra_rejections = rd.rejected_gate - rc.rejected_gate;
  EXPECT_GT(extra_rejections, 0.97 * dirty.false_detections) << GetParam();
  EXPECT_LE(rd.fused - rc.fused, 0.03 * dirty.false_detections) << GetParam();
  EXPECT_LT(rd.rmse, 1.2 * rc.rmse + 0.002) << "clean " << rc.rmse << " dirty " << rd.rmse;
  // With known ids, the false detections (id -1) are simply not associated.
  testing::IndoorOptions ids_opt;
  ids_opt.false_rate = 2.0;
  const auto with_ids = testing::make_indoor_dataset(120.0, 33, ids_opt);
  const RunResult ri = run(GetParam(), "id", with_ids);
  EXPECT_EQ(ri.unassociated, with_ids.false_detections);
}

TEST_P(IndoorFuserTest, NoiseFreeDataIsTrackedExactlyAcrossLandmarkUpdatesAndLostOdometry) {
  // Constant-rate extrapolation between odometry samples and the proportional remainder are
  // exact when the wheel speeds are nearly constant: with noise-free data the filter stays on
  // the truth (to the rate change within one 20 ms interval: measured 2e-5 m EKF, 5e-5 m UKF),
  // also when 20 % of the odometry messages are lost and bridged at the next interval's rate.
  testing::IndoorOptions opt;
  opt.noise = false;
  opt.odometry_drop = 0.2;
  const auto data = testing::make_indoor_dataset(60.0, 34, opt);
  const RunResult r = run(GetParam(), "id", data);
  RecordProperty("rmse", std::to_string(r.rmse));
  EXPECT_LT(r.rmse, 2e-4) << GetParam();
}

// Nothing waits for the fusion lag: the fused state is at the newest measurement, and the
// estimate there, with noise-free data and a turn rate that changes (at up to 0.047
// rad/s^2), is exact to the rate change inside one 20 ms odometry interval (1e-5 rad).
TEST_P(IndoorFuserTest, TheEstimateAtTheNewestMeasurementIsExactOnNoiseFreeData) {
  testing::IndoorOptions opt;
  opt.noise = false;
  const auto data = testing::make_indoor_dataset(40.0, 36, opt);
  auto core = make_estimator(
      Config::parse(testing::indoor_scenario("id"), "indoor-test-scenario"), GetParam());
  struct Ignore final : RecordSink {
    void on_record(const UpdateRecord&, const Estimate*) override {}
  } ignore;
  double worst = 0.0;
  int checked = 0;
  for (const auto& m : data.measurements) {
    core->push(m, ignore);
    const Utime now = core->newest();
    Estimate e;
    if (now < 5000000 || now % 100000 != 0 || !core->estimate_at(now, e)) continue;
    ASSERT_EQ(core->fused_until(), now);  // fused on arrival
    const auto truth = testing::indoor_truth_at(data, now);
    worst = std::max(worst, std::abs(std::remainder(e.x[2] - truth.theta, 2.0 * filter::kPi)));
    ++checked;
  }
  EXPECT_GT(checked, 300);
  EXPECT_LT(worst, 5e-5) << GetParam();
}

// Odometry stops for 3 s while the robot turns (a stalled driver). The filter extrapolates
// at the last rate; the turn rate changed meanwhile, so the heading is off by a tenth of a
// radian or more when the LRF sees the landmarks again (over ten bearing sigmas). Without extrapolation noise the
// filter is sure of the wrong heading and rejects the landmarks that would correct it; with
// the extrapolation noise (small accelerations, then after odometry_timeout = 0.5 s a robot
// taken at rest that may still move at its top speed) the uncertainty grows over the outage
// and it recovers.
TEST_P(IndoorFuserTest, AnOdometryOutageGrowsTheUncertaintyInsteadOfLosingTheTrack) {
  testing::IndoorOptions opt;
  opt.outage_from = 30.0;
  opt.outage_to = 33.0;
  const auto data = testing::make_indoor_dataset(60.0, 35, opt);
  std::string with = testing::indoor_scenario("id");
  const std::string process = "wheel_correlation: 0.3}";
  with.replace(with.find(process), process.size(),
               "wheel_correlation: 0.3,\n            extrapolation: {acceleration: 0.05, "
               "angular_acceleration: 0.15, max_speed: 0.8, max_turn_rate: 0.8}}");
  const RunResult plain = run(GetParam(), "id", data);
  const RunResult honest = run(GetParam(), "id", data, with);
  EXPECT_GT(plain.mean_nees, 10.0) << "the outage should hurt an over-confident filter";
  EXPECT_LT(honest.mean_nees, 6.0);
  EXPECT_LT(honest.rejected_gate, plain.rejected_gate / 4) << plain.rejected_gate;
  EXPECT_LT(honest.max_error, 0.5 * plain.max_error);
  RecordProperty("plain", std::to_string(plain.mean_nees) + " " + std::to_string(plain.max_error) +
                              " " + std::to_string(plain.rejected_gate));
  RecordProperty("honest", std::to_string(honest.mean_nees) + " " +
                               std::to_string(honest.max_error) + " " +
                               std::to_string(honest.rejected_gate));
}

INSTANTIATE_TEST_SUITE_P(BothFilters, IndoorFuserTest, ::testing::Values("ekf", "ukf"));

TEST(IndoorEstimatorConfig, RejectsBadConfiguration) {
  const auto bad = [](const std::string& from, const std::string& to) {
    std::string s = testing::indoor_scenario("id");
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    return Config::parse(s, "indoor-test-scenario");
  };
  EXPECT_THROW(make_estimator(bad("track: 0.5", "track: -0.5"), "ekf"), ConfigError);
  EXPECT_THROW(make_estimator(bad("wheel_correlation: 0.3", "wheel_correlation: 1.0"), "ekf"),
               ConfigError);
  EXPECT_THROW(make_estimator(bad("association: id", "association: magic"), "ekf"), ConfigError);
  EXPECT_THROW(make_estimator(bad("{id: 2,", "{id: 1,"), "ekf"), ConfigError);  // duplicate id
  EXPECT_THROW(make_estimator(bad("type: odometry", "type: landmark"), "ekf"), ConfigError);
  EXPECT_THROW(make_estimator(bad("heading: 1.5707963267948966, ", ""), "ukf"), ConfigError);
  try {
    make_estimator(bad("track: 0.5", "track: -0.5"), "ekf");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("indoor-test-scenario"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("track"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kfloc::estimator

#include <gtest/gtest.h>

#include <cmath>

#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"
#include "kfloc/filter/ekf.hpp"
#include "kfloc/models/underwater_process.hpp"
#include "synthetic_underwater.hpp"

namespace kfloc::estimator {
namespace {

struct RunResult {
  double rmse = 0.0;
  double mean_nees = 0.0;
  int samples = 0;
  int fused = 0, rejected = 0;
  std::int64_t resets = 0;
  Estimate last;  // the last fused posterior
};

// Runs a filter over a synthetic data set; error statistics over the fused posteriors
// after a 20 s warm-up.
class Scorer final : public RecordSink {
 public:
  explicit Scorer(const testing::Dataset& d) : data_(d) {}
  void on_record(const UpdateRecord& r, const Estimate* post) override {
    if (r.result == FuseResult::Fused) ++result.fused;
    if (r.result == FuseResult::RejectedGate) ++result.rejected;
    if (post == nullptr || post->utime < 20000000) return;
    result.last = *post;
    const Eigen::Vector3d e = post->position - testing::truth_at(data_, post->utime);
    sum_sq_ += e.squaredNorm();
    nees_ += e.dot(post->position_covariance.ldlt().solve(e));
    ++result.samples;
  }
  RunResult finish(const EstimatorCore& core) {
    result.rmse = std::sqrt(sum_sq_ / result.samples);
    result.mean_nees = nees_ / result.samples;
    result.resets = core.resets();
    return result;
  }
  RunResult result;

 private:
  const testing::Dataset& data_;
  double sum_sq_ = 0.0, nees_ = 0.0;
};

RunResult run(const std::string& algorithm, const testing::Dataset& data,
              const std::string& scenario = testing::kScenario) {
  auto core = make_estimator(Config::parse(scenario, "test-scenario"), algorithm);
  Scorer scorer(data);
  for (const auto& m : data.measurements) {
    core->push(m, scorer);
  }
  return scorer.finish(*core);
}

class UnderwaterFuserTest : public ::testing::TestWithParam<std::string> {};

TEST_P(UnderwaterFuserTest, InitialisesAndTracksTheVehicle) {
  const auto data = testing::make_dataset(120.0, 21);
  const RunResult r = run(GetParam(), data);
  ASSERT_GT(r.samples, 5000);
  EXPECT_EQ(r.resets, 0);
  // Ranges of sigma 0.1 m at 40 Hz in total, with DVL and depth: well below the range sigma.
  EXPECT_LT(r.rmse, 0.08) << GetParam();
  // Position NEES (3 dof) averages near 3 for a consistent filter. The samples are strongly
  // autocorrelated, so the interval is wide on purpose: [1, 6] catches a filter that is
  // over- or under-confident by more than a factor of two in variance.
  EXPECT_GT(r.mean_nees, 1.0) << GetParam();
  EXPECT_LT(r.mean_nees, 6.0) << GetParam();
}

TEST_P(UnderwaterFuserTest, GatingKeepsOutliersOut) {
  const auto clean = testing::make_dataset(120.0, 22, 0.0);
  const auto dirty = testing::make_dataset(120.0, 22, 0.05);
  const RunResult rc = run(GetParam(), clean);
  const RunResult rd = run(GetParam(), dirty);
  // 5% of 4800 ranges are outliers of 5..25 m: the gate rejects them (and at 0.999 about
  // 0.1% of the good ones), and the error stays within 1.2x of the clean run.
  EXPECT_GT(rd.rejected, 150);
  EXPECT_LT(rd.rejected, 330);
  EXPECT_LT(rd.rmse, 1.2 * rc.rmse + 0.005) << "clean " << rc.rmse << " dirty " << rd.rmse;
  EXPECT_EQ(rd.resets, 0);
}

// A range error common to every beacon (0.4 m, e.g. a sound-speed error): the 6-state
// model takes it for position, the 11-state model estimates it as its range_error state
// (separable because the four beacons surround the vehicle) and keeps the position.
TEST_P(UnderwaterFuserTest, EstimatesACommonRangeError) {
  const double error = 0.4;
  const auto biased = testing::make_dataset(200.0, 23, 0.0, error);
  const auto unbiased = testing::make_dataset(200.0, 23);
  const RunResult plain = run(GetParam(), biased);
  const RunResult modelled = run(GetParam(), biased, testing::scenario_with_sensor_errors());
  const RunResult reference = run(GetParam(), unbiased, testing::scenario_with_sensor_errors());
  ASSERT_EQ(modelled.last.n, 11);
  EXPECT_EQ(plain.last.n, 6);
  const double estimated = modelled.last.x[models::uw::kBr];
  const double sigma = std::sqrt(modelled.last.P(models::uw::kBr, models::uw::kBr));
  EXPECT_NEAR(estimated, error, 3.0 * sigma) << "sigma " << sigma;
  EXPECT_LT(sigma, 0.1);
  EXPECT_NEAR(reference.last.x[models::uw::kBr], 0.0, 3.0 * sigma);
  EXPECT_LT(modelled.rmse, 0.2 * plain.rmse) << "6-state " << plain.rmse;
  EXPECT_LT(modelled.rmse, 1.1 * reference.rmse) << "no error " << reference.rmse;
  EXPECT_GT(modelled.mean_nees, 1.0);
  EXPECT_LT(modelled.mean_nees, 6.0);
  EXPECT_EQ(modelled.resets, 0);
}

TEST(UnderwaterFuserConfig, SensorErrorsNeedEveryTermWithPositiveSigma) {
  const auto with = [](const std::string& from, const std::string& to) {
    std::string s = testing::scenario_with_sensor_errors();
    s.replace(s.find(from), from.size(), to);
    return Config::parse(s, "test-scenario");
  };
  EXPECT_NO_THROW(make_estimator(with("depth:", "depth:"), "ukf"));
  try {
    make_estimator(with("range: {sigma: 0.5", "range: {sigma: 0.0"), "ekf");
    FAIL() << "a zero sigma was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor_errors.range.sigma"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_estimator(with("    depth: {sigma: 0.02, tau: 1.0}\n", ""), "ekf"), ConfigError);
  EXPECT_THROW(make_estimator(with("tau: 100.0", "tau: -1.0"), "ekf"), ConfigError);
  const Config typo = with("tau: 100.0", "tau: 100.0, rho: 1");  // as the processes check it
  make_estimator(typo, "ekf");
  EXPECT_THROW(typo.child("estimator").finish(), ConfigError);
}

INSTANTIATE_TEST_SUITE_P(BothFilters, UnderwaterFuserTest, ::testing::Values("ekf", "ukf"));

}  // namespace
}  // namespace kfloc::estimator

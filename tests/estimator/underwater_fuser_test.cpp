#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimator/sensor_kind_info.hpp"
#include "kfloc/estimator/underwater_fuser.hpp"
#include "kfloc/filter/ekf.hpp"
#include "kfloc/filter/ukf.hpp"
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

// kScenario with its `process` section replaced by `process` (a YAML flow mapping).
std::string scenario_with_process(const std::string& process) {
  std::string s = testing::kScenario;
  const std::string before = "  process: {acceleration_noise: [0.05, 0.05, 0.02]}\n";
  s.replace(s.find(before), before.size(), "  process: " + process + "\n");
  return s;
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

// The start takes the DVL's velocity from its two latest samples when they agree, and waits
// for them up to init_window (1 s) after the position is at hand. The data set has its first
// ranges and DVL sample at t = 0 and a DVL sample every 0.2 s:
// - as it is, the start is at the second DVL sample (0.2 s);
// - with the first DVL sample an outlier (30 sigma on u and v) it disagrees with the second,
//   and the start is at the third (0.4 s), from the two good ones: nothing resets. (Taken
//   as the velocity with the DVL's covariance it would make the gate refuse the good samples
//   after it until the run of five refusals reset the filter.)
// - without any DVL sample it is at 1 s, with the velocity prior.
TEST_P(UnderwaterFuserTest, TheStartTakesTheVelocityFromTwoAgreeingDvlSamples) {
  struct FirstEstimates final : RecordSink {
    void on_record(const UpdateRecord&, const Estimate* post) override {
      if (post == nullptr) return;
      if (start < 0) start = post->utime;
      if (post->utime > start + 2000000) return;
      const double e = post->x[models::uw::kU] - 1.0;  // the truth's u: 1 m/s forward
      worst_u = std::max(worst_u, e * e / post->P(models::uw::kU, models::uw::kU));
    }
    Utime start = -1;
    double worst_u = 0.0;
  };
  const auto run_from_start = [&](const testing::Dataset& data, std::int64_t& resets) {
    auto core = make_estimator(Config::parse(testing::kScenario, "test-scenario"), GetParam());
    FirstEstimates first;
    for (const auto& m : data.measurements) core->push(m, first);
    resets = core->resets();
    return first;
  };
  const auto data = testing::make_dataset(60.0, 25);
  std::int64_t resets = -1;
  const FirstEstimates clean = run_from_start(data, resets);
  EXPECT_EQ(clean.start, 200000);
  EXPECT_EQ(resets, 0);
  EXPECT_LT(clean.worst_u, 25.0) << GetParam();

  const auto is_dvl = [](const Measurement& m) { return m.kind == SensorKind::Velocity; };
  auto outlier = data;
  const auto first_dvl =
      std::find_if(outlier.measurements.begin(), outlier.measurements.end(), is_dvl);
  ASSERT_NE(first_dvl, outlier.measurements.end());
  ASSERT_EQ(first_dvl->utime, 0);
  first_dvl->z[0] += 3.0;
  first_dvl->z[1] += 3.0;
  const FirstEstimates after_outlier = run_from_start(outlier, resets);
  EXPECT_EQ(after_outlier.start, 400000);
  EXPECT_EQ(resets, 0);
  EXPECT_LT(after_outlier.worst_u, 25.0) << GetParam();

  auto silent = data;
  silent.measurements.erase(
      std::remove_if(silent.measurements.begin(), silent.measurements.end(), is_dvl),
      silent.measurements.end());
  const FirstEstimates without_dvl = run_from_start(silent, resets);
  EXPECT_EQ(without_dvl.start, 1000000);
  EXPECT_EQ(resets, 0);
  // The prior (0, sigma 0.5) is 2 sigma from the true 1 m/s.
  EXPECT_LT(without_dvl.worst_u, 25.0) << GetParam();
}

// A velocity the DVL contradicts more than max_consecutive_dvl_rejections (5) times in a row
// is the filter's error, not the DVL's: the sixth refusal in a row resets the fuser, five do
// not (30-sigma DVL samples from t = 30 s).
TEST_P(UnderwaterFuserTest, MoreThanFiveDvlRefusalsInARowResetTheFilter) {
  for (const int refused : {5, 6}) {
    auto data = testing::make_dataset(60.0, 26);
    int corrupted = 0;
    for (auto& m : data.measurements) {
      if (m.kind != SensorKind::Velocity || m.utime < 30000000 || corrupted == refused) continue;
      m.z[0] += 3.0;
      ++corrupted;
    }
    const RunResult r = run(GetParam(), data);
    EXPECT_EQ(r.resets, refused == 6 ? 1 : 0) << refused << " refusals, " << GetParam();
    EXPECT_LT(r.rmse, 0.2) << refused << " refusals, " << GetParam();
  }
}

// The turn term of Q, k^2 (|w|^2 I - w w'), reads the AHRS's body rate. The data set turns
// at a constant yaw rate, w = (0, 0, 0.025) rad/s, so the truth puts nothing on the heave
// axis. White noise of sd 0.05 rad/s on p and q would add k^2 2 sd^2 = 0.02 m^2/s^3 (k = 2) to
// the heave's spectral density, 50 times its floor of 4e-4: the heave's posterior variance,
// which the DVL's w holds near sqrt(Sa R dt) in steady state, grows about 7-fold. With
// process.turn_rate_smoothing at 1 s the low-pass divides the noise's variance by about 200,
// and the variance stays within 30 % of the run with noise-free rates.
TEST_P(UnderwaterFuserTest, TheTurnTermReadsASmoothedRateNotTheRatesNoise) {
  const auto heave_variance = [&](const std::string& process, double rate_sigma) {
    auto data = testing::make_dataset(60.0, 28);
    std::mt19937_64 rng(29);
    std::normal_distribution<double> noise(0.0, rate_sigma);
    for (auto& m : data.measurements) {
      if (m.kind != SensorKind::Attitude) continue;
      m.z[AttitudeZ::p] += noise(rng);
      m.z[AttitudeZ::q] += noise(rng);
    }
    struct Last final : RecordSink {
      void on_record(const UpdateRecord&, const Estimate* post) override {
        if (post != nullptr) estimate = *post;
      }
      Estimate estimate;
    } last;
    auto core =
        make_estimator(Config::parse(scenario_with_process(process), "test-scenario"), GetParam());
    for (const auto& m : data.measurements) core->push(m, last);
    EXPECT_EQ(core->resets(), 0);
    return last.estimate.P(models::uw::kW, models::uw::kW);
  };
  const std::string raw = "{acceleration_noise: [0.02, 0.02, 0.02], turn_noise: 2.0}";
  const std::string smoothed =
      "{acceleration_noise: [0.02, 0.02, 0.02], turn_noise: 2.0, turn_rate_smoothing: 1.0}";
  const double clean = heave_variance(raw, 0.0);
  EXPECT_GT(heave_variance(raw, 0.05), 3.0 * clean) << GetParam();
  const double filtered = heave_variance(smoothed, 0.05);
  EXPECT_LT(filtered, 1.3 * clean) << GetParam();
  EXPECT_GT(filtered, 0.9 * clean) << GetParam();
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

// A ship-side USBL at 1 Hz (transceiver at (0, -100, 2), slant range 0.1 m, azimuth and
// elevation 0.5 deg, drawn in those coordinates as the driver draws them), merged into the
// data set in time order as sensor `sensor`; with keep_ranges false the ranges are dropped.
testing::Dataset with_usbl(const testing::Dataset& in, unsigned seed, bool keep_ranges, int sensor) {
  const Eigen::Vector3d transceiver(0.0, -100.0, 2.0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  testing::Dataset out;
  out.truth = in.truth;
  for (const auto& m : in.measurements) {
    if (m.kind == SensorKind::Range && !keep_ranges) continue;
    out.measurements.push_back(m);
    if (m.kind != SensorKind::Attitude || m.utime % 1000000 != 0) continue;
    const Eigen::Vector3d d = testing::truth_at(in, m.utime) - transceiver;
    const double r = d.norm() + 0.1 * unit(rng);
    const double azimuth = std::atan2(d.y(), d.x()) + 0.0087266 * unit(rng);
    const double elevation = std::atan2(d.z(), d.head<2>().norm()) + 0.0087266 * unit(rng);
    const Eigen::Vector3d fix = transceiver + r * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                  std::cos(elevation) * std::sin(azimuth),
                                                                  std::sin(elevation));
    Measurement u;
    u.utime = m.utime;
    u.sensor = sensor;
    u.kind = SensorKind::Usbl;
    u.dim = 6;
    u.z = {fix.x(), fix.y(), fix.z(), transceiver.x(), transceiver.y(), transceiver.z()};
    out.measurements.push_back(u);
  }
  return out;
}

std::string scenario_with_usbl(bool keep_ranges) {
  std::string s = testing::kScenario;
  if (!keep_ranges) {
    for (int k = 1; k <= 4; ++k) {
      const auto begin = s.find("    range" + std::to_string(k) + ":");
      s.erase(begin, s.find('\n', begin) + 1 - begin);
    }
  }
  return s + "    usbl: {channel: SENSOR_USBL, type: usbl, noise: {covariance: [0.1, 0.0087266, 0.0087266]}}\n";
}

// Without beacons the filter initialises from a USBL fix and tracks well below the single
// fix's error (about 1 m across the line of sight at 60-140 m) and consistently; beside the
// beacons the USBL is one more, weaker source and does not make the estimate worse.
TEST_P(UnderwaterFuserTest, UsblAloneInitialisesAndTracksAndHelpsBesideTheBeacons) {
  const auto data = testing::make_dataset(200.0, 24);
  const RunResult alone = run(GetParam(), with_usbl(data, 5, false, 3), scenario_with_usbl(false));
  ASSERT_GT(alone.samples, 8000);
  EXPECT_EQ(alone.resets, 0);
  // 10001 depth, 1001 DVL and 201 USBL samples: all fused but those of the first second
  // (the second fix confirms the first before the filter starts, about 57) and the gate's
  // 0.1 % (about 11).
  EXPECT_GT(alone.fused, 11100);
  EXPECT_LT(alone.rmse, 0.6) << GetParam();
  EXPECT_GT(alone.mean_nees, 1.0) << GetParam();
  EXPECT_LT(alone.mean_nees, 6.0) << GetParam();

  const RunResult beacons = run(GetParam(), data);
  const RunResult both = run(GetParam(), with_usbl(data, 5, true, 7), scenario_with_usbl(true));
  EXPECT_LT(both.rmse, 1.02 * beacons.rmse) << "beacons alone " << beacons.rmse;
  EXPECT_EQ(both.resets, 0);
}

// `depth_2` (a second depth error) selects the 15-state model, which nests the 14-state one:
// without `ahrs` it is refused naming the key; with both the estimate has 15 states.
TEST(UnderwaterFuserConfig, ASecondDepthErrorIsThe15StateModelAndNeedsTheAhrsTerm) {
  std::string alone = testing::scenario_with_sensor_errors();
  const std::string depth = "    depth: {sigma: 0.02, tau: 1.0}\n";
  const std::string second = "    depth_2: {sigma: 0.005, tau: 2.5}\n";
  alone.insert(alone.find(depth) + depth.size(), second);
  try {
    make_estimator(Config::parse(alone, "test-scenario"), "ekf");
    FAIL() << "depth_2 without ahrs was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor_errors.depth_2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ahrs"), std::string::npos) << e.what();
  }
  std::string both = alone;
  both.insert(both.find(second) + second.size(),
              "    ahrs: {sigma: [0.01, 0.01, 0.01], tau: 60.0}\n");
  for (const char* algorithm : {"ekf", "ukf"}) {
    const auto core = make_estimator(Config::parse(both, "test-scenario"), algorithm);
    const auto names = core->state_names();
    ASSERT_EQ(names.size(), 15u) << algorithm;
    EXPECT_EQ(names[models::uw::kBd2], "depth_error_2");
  }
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

// Without beacons a filter that has lost track would refuse every fix for ever: when the
// fixes move 30 m at once (here the reported transceiver; a lost filter looks the same), six
// refusals in a row reset it and it re-initialises from the fixes, tracking them again.
TEST_P(UnderwaterFuserTest, UsblAloneRecoversFromLostTrackAfterRefusalsInARow) {
  auto data = with_usbl(testing::make_dataset(120.0, 25), 6, false, 3);
  for (auto& m : data.measurements) {
    if (m.kind == SensorKind::Usbl && m.utime >= 60000000) m.z[UsblZ::n] += 30.0;
  }
  const RunResult r = run(GetParam(), data, scenario_with_usbl(false));
  EXPECT_EQ(r.resets, 1);
  // The last estimate follows the shifted fixes: 30 m north of the truth, within 1 m.
  const Eigen::Vector3d e = r.last.position - testing::truth_at(data, r.last.utime);
  EXPECT_NEAR(e.x(), 30.0, 1.0) << GetParam();
  EXPECT_LT(e.tail<2>().norm(), 1.0) << GetParam();
}

// The filter does not start from one fix: with the first fix 8 m off (a wrong detection),
// it initialises when two agree (the second and third), so its first estimate is within the
// fixes' own error and it never needs a reset.
TEST_P(UnderwaterFuserTest, UsblAloneDoesNotInitialiseFromAnOutlierFix) {
  auto data = with_usbl(testing::make_dataset(30.0, 26), 7, false, 3);
  for (auto& m : data.measurements) {
    if (m.kind == SensorKind::Usbl) {
      m.z[UsblZ::e] += 8.0;
      break;
    }
  }
  struct FirstEstimate final : RecordSink {
    void on_record(const UpdateRecord&, const Estimate* post) override {
      if (post != nullptr && !seen) {
        first = *post;
        seen = true;
      }
    }
    Estimate first;
    bool seen = false;
  } sink;
  auto core = make_estimator(Config::parse(scenario_with_usbl(false), "test-scenario"), GetParam());
  for (const auto& m : data.measurements) core->push(m, sink);
  ASSERT_TRUE(sink.seen);
  EXPECT_GE(sink.first.utime, 2000000);  // not before the second fix
  EXPECT_LT((sink.first.position - testing::truth_at(data, sink.first.utime)).norm(), 2.0);
  EXPECT_EQ(core->resets(), 0);
}

TEST(UnderwaterFuserConfig, UsblNoiseIsSphericalWithoutADistanceForm) {
  EXPECT_NO_THROW(make_estimator(Config::parse(scenario_with_usbl(false), "test-scenario"), "ekf"));
  std::string linear = scenario_with_usbl(false);
  const std::string from = "0.0087266]}";
  linear.replace(linear.rfind(from), from.size(), "0.0087266], form: linear, slope: [0.001, 0.0, 0.0]}");
  try {
    make_estimator(Config::parse(linear, "test-scenario"), "ekf");
    FAIL() << "a distance form was accepted for the USBL";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("usbl.noise.form"), std::string::npos) << e.what();
  }
}

// The tables the list of kinds generates: every underwater kind but the AHRS (the process
// model's input) is an update of the fuser, in its own file, for every filter the estimator
// builds; the indoor kinds are not. A kind listed as `fuser` by mistake would have its
// measurements refused as invalid. The ranges and the USBL can start the filter.
template <class Fuser>
void expect_underwater_kinds_update(const char* filter) {
  for (std::size_t i = 0; i < kSensorKindCount; ++i) {
    const auto kind = static_cast<SensorKind>(i);
    const bool underwater = std::string(kind_info(kind).model) == "underwater";
    EXPECT_EQ(Fuser::updates(kind), underwater && kind != SensorKind::Attitude)
        << to_string(kind) << " with " << filter;
    EXPECT_EQ(Fuser::starts(kind), kind == SensorKind::Range || kind == SensorKind::Usbl)
        << to_string(kind) << " with " << filter;
  }
}
TEST(UnderwaterFuserKinds, EveryUnderwaterMeasurementKindIsAnUpdateOfEveryFilter) {
  using filter::Ekf;
  using filter::Ukf;
  using models::UnderwaterProcessT;
  expect_underwater_kinds_update<UnderwaterFuser<Ekf<UnderwaterProcessT<6>>>>("EKF 6");
  expect_underwater_kinds_update<UnderwaterFuser<Ukf<UnderwaterProcessT<6>>>>("UKF 6");
  expect_underwater_kinds_update<UnderwaterFuser<Ekf<UnderwaterProcessT<11>>>>("EKF 11");
  expect_underwater_kinds_update<UnderwaterFuser<Ukf<UnderwaterProcessT<11>>>>("UKF 11");
  expect_underwater_kinds_update<UnderwaterFuser<Ekf<UnderwaterProcessT<14>>>>("EKF 14");
  expect_underwater_kinds_update<UnderwaterFuser<Ukf<UnderwaterProcessT<14>>>>("UKF 14");
  expect_underwater_kinds_update<UnderwaterFuser<Ekf<UnderwaterProcessT<15>>>>("EKF 15");
  expect_underwater_kinds_update<UnderwaterFuser<Ukf<UnderwaterProcessT<15>>>>("UKF 15");
}

// A measurement is fused with its own sensor's entry: one whose kind is not its sensor's
// (a range given the depth sensor's index) is refused as of an unknown sensor, and the
// estimate does not move.
TEST_P(UnderwaterFuserTest, AMeasurementIsNotFusedWithAnotherKindsSensor) {
  const auto data = testing::make_dataset(30.0, 27);
  struct Last final : RecordSink {
    void on_record(const UpdateRecord& r, const Estimate* post) override {
      record = r;
      if (post != nullptr) estimate = *post;
    }
    UpdateRecord record;
    Estimate estimate;
  } sink;
  auto core = make_estimator(Config::parse(testing::kScenario, "test-scenario"), GetParam());
  Measurement last_range;
  for (const auto& m : data.measurements) {
    core->push(m, sink);
    if (m.kind == SensorKind::Range) last_range = m;
  }
  ASSERT_EQ(core->resets(), 0);
  const Estimate before = sink.estimate;
  Measurement wrong = last_range;
  wrong.utime += 1000;
  wrong.seq += 1;
  wrong.sensor = testing::kDepth;
  wrong.z[RangeZ::range] += 50.0;
  core->push(wrong, sink);
  EXPECT_EQ(sink.record.result, FuseResult::RejectedUnknownId)
      << static_cast<int>(sink.record.result);
  EXPECT_EQ(sink.estimate.utime, before.utime);
  EXPECT_EQ(sink.estimate.position, before.position);
}

// process.turn_noise is one k or three (per body axis), each >= 0; anything else is a
// ConfigError that names the key.
TEST(UnderwaterFuserConfig, TurnNoiseIsOneOrThreeNonNegativeNumbers) {
  const auto with_turn_noise = [](const std::string& value) {
    const std::string process =
        "{acceleration_noise: [0.05, 0.05, 0.02], turn_noise: " + value + "}";
    return make_estimator(Config::parse(scenario_with_process(process), "test-scenario"), "ekf");
  };
  EXPECT_NO_THROW(with_turn_noise("0.1"));
  EXPECT_NO_THROW(with_turn_noise("[0.15, 0.175, 0.14]"));
  for (const char* bad : {"-0.1", "[0.1, -0.1, 0.1]", "[0.1, 0.1]"}) {
    try {
      with_turn_noise(bad);
      ADD_FAILURE() << "turn_noise " << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("turn_noise"), std::string::npos) << e.what();
    }
  }
}

// Each kind's limit on refusals in a row is a key of the section, at least 1.
TEST(UnderwaterFuserConfig, RefusalLimitsAreSectionKeysOfAtLeastOne) {
  for (const char* key : {"max_consecutive_range_rejections", "max_consecutive_dvl_rejections",
                          "max_consecutive_usbl_rejections"}) {
    std::string s = scenario_with_usbl(true);
    s.replace(s.find("  lag: 0.3\n"), 11, "  lag: 0.3\n  " + std::string(key) + ": 0\n");
    try {
      make_estimator(Config::parse(s, "test-scenario"), "ekf");
      ADD_FAILURE() << key << " = 0 was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothFilters, UnderwaterFuserTest, ::testing::Values("ekf", "ukf"));

}  // namespace
}  // namespace kfloc::estimator

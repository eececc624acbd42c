// Loss of track and relocalisation in the indoor estimator, end to end through the
// engine on seeded synthetic data (indoor_synthetic.hpp): a kidnapped robot is found again
// with known and unknown ids, a normal run never relocalises, a run without an initial pose
// localises itself (global localisation), the status says LOST / RELOCALISING, and the
// configuration is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kfloc/estimator/estimator_core.hpp"
#include "kfloc/estimator/input_counters.hpp"
#include "kfloc/estimator/status_reporter.hpp"
#include "kfloc/filter/angles.hpp"
#include "indoor_synthetic.hpp"

namespace kfloc::estimator {
namespace {

std::string scenario(const std::string& association, bool global_start = false) {
  return testing::indoor_scenario_with_relocalisation(association, global_start);
}

// Position error of every fused posterior, and the track states seen.
class Recorder final : public RecordSink {
 public:
  Recorder(const testing::IndoorDataset& d, const EstimatorCore& core) : data_(d), core_(core) {}
  void on_record(const UpdateRecord&, const Estimate* post) override {
    states_seen[static_cast<int>(core_.track_state())] = true;
    if (post == nullptr) return;
    const auto truth = testing::indoor_truth_at(data_, post->utime);
    errors.push_back(
        {to_seconds(post->utime), std::hypot(post->x[0] - truth.x, post->x[1] - truth.y)});
  }
  // Worst error over the posteriors at or after t (s); -1 when there are none.
  double worst_after(double t) const {
    double w = -1.0;
    for (const auto& [at, e] : errors) {
      if (at >= t) w = std::max(w, e);
    }
    return w;
  }
  std::vector<std::pair<double, double>> errors;
  bool states_seen[3] = {false, false, false};

 private:
  const testing::IndoorDataset& data_;
  const EstimatorCore& core_;
};

struct Case {
  std::string algorithm;
  bool known_ids;
};

class IndoorRelocalisation : public ::testing::TestWithParam<Case> {};

// 60 s, kidnapped at 30 s by (-5 m, +3 m) and 90 deg, 0.3 false detections per scan.
// Detection needs 5 bad scans (1 s at 5 Hz), then one scan to relocalise and three to confirm:
// the posteriors from 5 s after the teleport on are expected within the tracking accuracy
// (RMSE ~1 cm, max ~3 cm on this data, indoor_fuser_test.cpp), bound 0.05 m as the issue's.
TEST_P(IndoorRelocalisation, AKidnappedRobotIsFoundAgainWithinFiveSeconds) {
  testing::IndoorOptions opt;
  opt.known_ids = GetParam().known_ids;
  opt.false_rate = 0.3;
  opt.kidnap_at = 30.0;
  opt.kidnap_dx = -5.0;
  opt.kidnap_dy = 3.0;
  opt.kidnap_dtheta = 0.5 * filter::kPi;
  const auto data = testing::make_indoor_dataset(60.0, 41, opt);
  auto core = make_estimator(
      Config::parse(scenario(GetParam().known_ids ? "id" : "nearest"), "reloc-test"),
      GetParam().algorithm);
  Recorder rec(data, *core);
  for (const auto& m : data.measurements) core->push(m, rec);
  // (LOST is passed through within one measurement when the scan that completes the bad run
  // already gives the pose.)
  EXPECT_TRUE(rec.states_seen[static_cast<int>(TrackState::Relocalising)]);
  EXPECT_EQ(core->track_state(), TrackState::Tracking);
  EXPECT_EQ(core->relocalisations(), 1);
  EXPECT_LT(rec.worst_after(10.0), 1.0);  // tracking before the kidnapping...
  const double before = [&] {
    double w = 0.0;
    for (const auto& [at, e] : rec.errors) {
      if (at >= 10.0 && at < 30.0) w = std::max(w, e);
    }
    return w;
  }();
  EXPECT_LT(before, 0.05);
  EXPECT_LT(rec.worst_after(35.0), 0.05);  // ...and again 5 s after it
}

// 120 s of normal data with false detections: the rule never fires.
TEST_P(IndoorRelocalisation, ANormalRunNeverRelocalises) {
  testing::IndoorOptions opt;
  opt.known_ids = GetParam().known_ids;
  opt.false_rate = 0.3;
  const auto data = testing::make_indoor_dataset(120.0, 42, opt);
  auto core = make_estimator(
      Config::parse(scenario(GetParam().known_ids ? "id" : "nearest"), "reloc-test"),
      GetParam().algorithm);
  Recorder rec(data, *core);
  for (const auto& m : data.measurements) core->push(m, rec);
  EXPECT_EQ(core->relocalisations(), 0);
  EXPECT_FALSE(rec.states_seen[static_cast<int>(TrackState::Lost)]);
  EXPECT_LT(rec.worst_after(10.0), 0.06);
}

// An over-confident filter (fixed R at the short-range sigma, 0.02 m, against 0.02 + 0.01 d
// up to 0.17 m) rejects many good observations, and the loss rule fires on it; the
// relocalised pose then agrees with the filter's (its track is right), so it is kept: no
// re-initialisation. (In config/indoor.yaml's ekf_fixed this happened ~90 times per 420 s
// run before the agreement test.)
TEST(IndoorRelocalisationConfig, AnOverconfidentFilterIsNotRelocalisedWhileOnTrack) {
  testing::IndoorOptions opt;
  opt.false_rate = 0.3;
  const auto data = testing::make_indoor_dataset(120.0, 46, opt);
  std::string s = scenario("id");
  const std::string adaptive = "form: linear,\n              slope: [0.01, 0.0]}";
  ASSERT_NE(s.find(adaptive), std::string::npos);
  s.replace(s.find(adaptive), adaptive.size(), "form: fixed}");
  auto core = make_estimator(Config::parse(s, "reloc-test"), "ekf");
  Recorder rec(data, *core);
  for (const auto& m : data.measurements) core->push(m, rec);
  EXPECT_EQ(core->relocalisations(), 0);
  EXPECT_LT(rec.worst_after(10.0), 0.2);
}

// Bad observations while lost (non-finite, negative, absurd ranges, ids the map does not have,
// scans of hundreds of clutter points) neither crash the search nor poison it: the robot is
// still found, within the same 5 s.
TEST(IndoorRelocalisationConfig, BadObservationsWhileLostDoNotPoisonTheSearch) {
  testing::IndoorOptions opt;
  opt.known_ids = false;
  opt.false_rate = 0.3;
  opt.kidnap_at = 20.0;
  opt.kidnap_dx = -5.0;
  opt.kidnap_dy = 3.0;
  opt.kidnap_dtheta = 0.5 * filter::kPi;
  auto data = testing::make_indoor_dataset(40.0, 48, opt);
  std::vector<Measurement> input;
  for (const auto& m : data.measurements) {
    input.push_back(m);
    if (m.kind != SensorKind::Landmark || m.part != 0) continue;
    const double bad[][2] = {{std::nan(""), 0.1}, {INFINITY, 0.0}, {-3.0, 0.2}, {1e300, 1.0},
                             {5.0, 1e300}, {0.0, 0.0}};
    int part = 100;
    for (const auto& z : bad) {
      Measurement b = m;
      b.part = part++;
      b.z[0] = z[0];
      b.z[1] = z[1];
      input.push_back(b);
    }
    Measurement unknown = m;
    unknown.part = part++;
    unknown.id = 999;
    input.push_back(unknown);
    if (to_seconds(m.utime) > 20.0 && to_seconds(m.utime) < 21.0) {
      for (int k = 0; k < 300; ++k) {  // a burst of clutter: more than the scan buffer holds
        Measurement c = m;
        c.part = part++;
        c.z[0] = 0.5 + 0.04 * k;
        c.z[1] = -2.0 + 0.013 * k;
        input.push_back(c);
      }
    }
  }
  auto core = make_estimator(Config::parse(scenario("nearest"), "reloc-test"), "ekf");
  Recorder rec(data, *core);
  for (const auto& m : input) core->push(m, rec);
  EXPECT_GE(core->relocalisations(), 1);
  EXPECT_EQ(core->track_state(), TrackState::Tracking);
  EXPECT_LT(rec.worst_after(25.0), 0.05);
  Estimate e;
  ASSERT_TRUE(core->estimate_at(core->fused_until(), e));
  EXPECT_TRUE(e.x.allFinite());
  EXPECT_TRUE(e.P.allFinite());
}

// No initial pose: LOST (uninitialised) until the first accepted scan, converged within 5 s.
TEST_P(IndoorRelocalisation, GlobalLocalisationWithoutAnInitialPose) {
  testing::IndoorOptions opt;
  opt.known_ids = GetParam().known_ids;
  opt.false_rate = 0.3;
  const auto data = testing::make_indoor_dataset(30.0, 43, opt);
  auto core = make_estimator(
      Config::parse(scenario(GetParam().known_ids ? "id" : "nearest", true), "reloc-test"),
      GetParam().algorithm);
  EXPECT_EQ(core->track_state(), TrackState::Lost);
  Recorder rec(data, *core);
  for (const auto& m : data.measurements) core->push(m, rec);
  EXPECT_TRUE(core->initialized());
  EXPECT_EQ(core->relocalisations(), 1);
  EXPECT_EQ(core->track_state(), TrackState::Tracking);
  ASSERT_FALSE(rec.errors.empty());
  EXPECT_LT(rec.errors.front().first, 1.0);  // the first scans suffice here
  EXPECT_LT(rec.worst_after(5.0), 0.05);
}

INSTANTIATE_TEST_SUITE_P(
    FiltersAndAssociation, IndoorRelocalisation,
    ::testing::Values(Case{"ekf", true}, Case{"ukf", true}, Case{"ekf", false},
                      Case{"ukf", false}),
    [](const ::testing::TestParamInfo<Case>& i) {
      return i.param.algorithm + (i.param.known_ids ? "_ids" : "_nearest");
    });

// Without a relocalisation section nothing changes: the same records as before the feature
// (the section only adds bookkeeping while it does not fire).
TEST(IndoorRelocalisationConfig, WithoutFiringTheTrackIsBitForBitTheSame) {
  testing::IndoorOptions opt;
  opt.false_rate = 0.3;
  const auto data = testing::make_indoor_dataset(40.0, 44, opt);
  auto plain = make_estimator(Config::parse(testing::indoor_scenario("id"), "a"), "ekf");
  auto reloc = make_estimator(Config::parse(scenario("id"), "b"), "ekf");
  struct Null final : RecordSink {
    void on_record(const UpdateRecord&, const Estimate*) override {}
  } sink;
  for (const auto& m : data.measurements) {
    plain->push(m, sink);
    reloc->push(m, sink);
  }
  Estimate a, b;
  ASSERT_TRUE(plain->estimate_at(plain->fused_until(), a));
  ASSERT_TRUE(reloc->estimate_at(reloc->fused_until(), b));
  EXPECT_EQ(reloc->relocalisations(), 0);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.P, b.P);
}

// Without an initial pose the status says LOST until the first accepted scan, RELOCALISING
// until three good scans, then (converged) OK; a status is due at every change.
TEST(IndoorRelocalisationConfig, StatusReportsLostRelocalisingAndOk) {
  testing::IndoorOptions opt;
  opt.kidnap_at = 10.0;
  opt.kidnap_dx = -5.0;
  opt.kidnap_dtheta = 0.5 * filter::kPi;
  const auto data = testing::make_indoor_dataset(20.0, 45, opt);
  auto core = make_estimator(Config::parse(scenario("id", true), "reloc-test"), "ekf");
  InputCounters counters(core->sensors().size());
  StatusOptions options;
  options.status_rate = 0.0;  // only on changes
  StatusReporter status(*core, counters, options);
  struct Sink final : RecordSink {
    StatusReporter& status;
    explicit Sink(StatusReporter& s) : status(s) {}
    void on_record(const UpdateRecord& r, const Estimate* post) override {
      status.processed(r, post);
    }
  } sink(status);
  std::vector<int> healths;
  for (const auto& m : data.measurements) {
    core->push(m, sink);
    status.accepted(m);  // after the push, as EstimatorNode does: the clock has the time then
    if (status.due()) {
      healths.push_back(status.status(0).health);
      status.reported();
    }
  }
  ASSERT_FALSE(healths.empty());
  EXPECT_EQ(healths.front(), +estimator_status_t::HEALTH_LOST);
  int entries = 0;  // into RELOCALISING: at start-up and after the kidnapping
  for (std::size_t i = 0; i < healths.size(); ++i) {
    entries += healths[i] == estimator_status_t::HEALTH_RELOCALISING &&
               (i == 0 || healths[i - 1] != estimator_status_t::HEALTH_RELOCALISING);
  }
  EXPECT_EQ(entries, 2);
  EXPECT_EQ(healths.back(), +estimator_status_t::HEALTH_OK);
  EXPECT_EQ(core->relocalisations(), 2);
}

TEST(IndoorRelocalisationConfig, RejectsBadConfiguration) {
  const auto bad = [](const std::string& s, const std::string& from, const std::string& to) {
    std::string t = s;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    return Config::parse(t, "reloc-test");
  };
  const std::string s = scenario("id");
  const auto expect_error = [](const Config& c, const std::string& key) {
    try {
      auto core = make_estimator(c, "ekf");
      c.child("estimator").finish();  // unknown keys, as kfloc-estimator and kfloc-replay check
      ADD_FAILURE() << "no error for " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("reloc-test"), std::string::npos) << e.what();
    }
  };
  expect_error(bad(s, "scans: 5", "scans: 0"), "scans");
  expect_error(bad(s, "min_fused_fraction: 0.5", "min_fused_fraction: 1.5"), "min_fused_fraction");
  expect_error(bad(s, "    max_hypotheses: 2000\n", ""), "max_hypotheses");        // missing
  expect_error(bad(s, "margin: 1", "margin: 1\n    magic: 2"), "magic");            // unknown
  expect_error(bad(s, "covariance_inflation: 4.0", "covariance_inflation: 0.5"),
               "covariance_inflation");
  expect_error(bad(s, "min_inliers: 4", "min_inliers: 1"), "min_inliers");
  // No initial pose needs relocalisation.
  std::string g = testing::indoor_scenario("id");
  const auto at = g.find("  initial: {");
  g.replace(at, g.find('\n', at) - at, "  initial: unknown");
  expect_error(Config::parse(g, "reloc-test"), "initial");
  expect_error(bad(scenario("id", true), "initial: unknown", "initial: somewhere"), "initial");
}

}  // namespace
}  // namespace kfloc::estimator

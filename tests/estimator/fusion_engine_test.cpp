#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "kfloc/estimator/estimator_core.hpp"
#include "synthetic_underwater.hpp"

namespace kfloc::estimator {
namespace {

using testing::make_dataset;

class NullSink final : public RecordSink {
 public:
  void on_record(const UpdateRecord& r, const Estimate*) override {
    if (r.result == FuseResult::Fused) ++fused;
    if (r.result == FuseResult::RejectedGate) ++rejected;
  }
  int fused = 0, rejected = 0;
};

std::unique_ptr<EstimatorCore> make(const std::string& algorithm) {
  return make_estimator(Config::parse(testing::kScenario, "test-scenario"), algorithm);
}

Estimate run(EstimatorCore& core, const std::vector<Measurement>& arrivals, NullSink& sink) {
  for (const auto& m : arrivals) {
    core.push(m, sink);
  }
  Estimate e;
  EXPECT_TRUE(core.estimate_at(core.fused_until(), e));
  return e;
}

class FusionEngineTest : public ::testing::TestWithParam<std::string> {};

// Measurements delayed by up to 0.25 s (inside the 0.3 s lag) and so arriving out of
// order give exactly the estimate that time-ordered arrival gives: every late one rewinds
// the filter and fuses the horizon after it again. Seeds 5 and 6, two delay spreads.
TEST_P(FusionEngineTest, OutOfOrderInsideTheHorizonEqualsOrdered) {
  for (const auto& [seed, max_delay] : {std::pair<unsigned, Utime>{5, 250000}, {6, 40000}}) {
  const auto data = make_dataset(60.0, 11);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Utime> delay(0, max_delay);
  std::vector<std::pair<Utime, Measurement>> late;
  for (const auto& m : data.measurements) late.push_back({m.utime + delay(rng), m});
  std::stable_sort(late.begin(), late.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Measurement> shuffled;
  for (const auto& p : late) shuffled.push_back(p.second);
  ASSERT_NE(std::mismatch(shuffled.begin(), shuffled.end(), data.measurements.begin(),
                          [](const Measurement& a, const Measurement& b) {
                            return a.utime == b.utime && a.sensor == b.sensor;
                          }).first,
            shuffled.end())
      << "the shuffle did not reorder anything";

  auto ordered_core = make(GetParam());
  auto shuffled_core = make(GetParam());
  NullSink a, b;
  const Estimate ordered = run(*ordered_core, data.measurements, a);
  const Estimate reordered = run(*shuffled_core, shuffled, b);
  EXPECT_GT(shuffled_core->rewinds(), 1000);
  // The records tell each measurement's first fusion; a re-fused one may have been gated
  // differently the first time (before the late one was in): a handful in 5,700.
  EXPECT_NEAR(a.fused, b.fused, 0.002 * a.fused);
  EXPECT_GT(a.fused, 1000);
  EXPECT_EQ(ordered.utime, reordered.utime);
  for (int i = 0; i < ordered.n; ++i) {
    EXPECT_EQ(ordered.x[i], reordered.x[i]) << "state " << i;
    for (int j = 0; j < ordered.n; ++j) EXPECT_EQ(ordered.P(i, j), reordered.P(i, j));
  }
  }
}

// Data older than what was already fused is counted as late and dropped.
TEST_P(FusionEngineTest, TooLateIsDropped) {
  const auto data = make_dataset(10.0, 3);
  auto core = make(GetParam());
  NullSink sink;
  for (const auto& m : data.measurements) {
    core->push(m, sink);
  }
  Measurement old = data.measurements[data.measurements.size() / 2];
  ASSERT_LT(old.utime, core->fused_until());
  EXPECT_EQ(core->push(old, sink), FuseResult::Late);
}

// A NaN or Inf measurement is refused at the door and never reaches the state.
TEST_P(FusionEngineTest, NonFiniteInputIsRejected) {
  const auto data = make_dataset(20.0, 4);
  auto core = make(GetParam());
  NullSink sink;
  for (const auto& m : data.measurements) {
    core->push(m, sink);
  }
  Estimate before;
  ASSERT_TRUE(core->estimate_at(core->fused_until(), before));
  Measurement bad = data.measurements.back();
  bad.utime = core->newest();
  bad.sensor = testing::kRange1;
  bad.kind = SensorKind::Range;
  bad.id = 1;
  bad.dim = 1;
  bad.z[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(core->push(bad, sink), FuseResult::RejectedInvalid);
  bad.z[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(core->push(bad, sink), FuseResult::RejectedInvalid);
  Estimate after;
  ASSERT_TRUE(core->estimate_at(core->fused_until(), after));
  EXPECT_TRUE(after.x.allFinite());
  EXPECT_TRUE(after.P.allFinite());
}

INSTANTIATE_TEST_SUITE_P(BothFilters, FusionEngineTest, ::testing::Values("ekf", "ukf"));

}  // namespace
}  // namespace kfloc::estimator

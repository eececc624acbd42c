// Loss detection (filter/loss_detector.hpp) and relocalisation from one scan
// (models/landmark_relocaliser.hpp): the rule's edges, poses recovered from scans with known
// and unknown ids with false detections, no wrong pose accepted, bounded work, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "kfloc/filter/angles.hpp"
#include "kfloc/filter/loss_detector.hpp"
#include "kfloc/models/landmark_relocaliser.hpp"

namespace kfloc {
namespace {

using filter::LossDetector;
using models::LandmarkRelocaliser;
using models::ScanObservation;

TEST(LossDetector, FiresAfterTheConfiguredRunOfBadScansOnly) {
  LossDetector d({3, 0.5, 5});
  for (int i = 0; i < 4; ++i) EXPECT_EQ(d.scan(6, 1), LossDetector::Verdict::Bad);
  EXPECT_FALSE(d.lost());
  // Too few candidates: says nothing, does not break the run.
  EXPECT_EQ(d.scan(2, 0), LossDetector::Verdict::Neutral);
  EXPECT_FALSE(d.lost());
  EXPECT_EQ(d.scan(3, 1), LossDetector::Verdict::Bad);  // 1 < 0.5 x 3
  EXPECT_TRUE(d.lost());
  d.reset();
  EXPECT_FALSE(d.lost());
  // A good scan (half or more fused) resets the run.
  for (int i = 0; i < 4; ++i) d.scan(6, 0);
  EXPECT_EQ(d.scan(6, 3), LossDetector::Verdict::Good);
  for (int i = 0; i < 4; ++i) d.scan(6, 0);
  EXPECT_FALSE(d.lost());
  // Nonsense counts are neutral.
  EXPECT_EQ(d.scan(-1, 0), LossDetector::Verdict::Neutral);
}

// The landmarks of config/indoor.yaml (35 reflectors, corners and pillars in 100 m x 40 m).
std::vector<models::RangeBearing> floor_landmarks() {
  const double p[35][2] = {
      {5.0, 18.05},  {20.0, 18.05}, {30.0, 18.05}, {45.0, 18.05}, {55.0, 18.05}, {68.0, 18.05},
      {80.0, 18.05}, {97.0, 18.05}, {10.0, 21.95}, {25.0, 21.95}, {40.0, 21.95}, {52.0, 21.95},
      {65.0, 21.95}, {78.0, 21.95}, {88.0, 21.95}, {0.05, 20.0},  {99.95, 20.0}, {25.1, 0.1},
      {49.9, 0.1},   {49.9, 17.9},  {25.1, 17.9},  {37.5, 0.05},  {25.05, 9.0}, {49.95, 9.0},
      {70.0, 31.0},  {80.0, 31.0},  {90.0, 31.0},  {60.1, 39.9},  {99.9, 39.9}, {99.9, 22.1},
      {60.1, 22.1},  {80.0, 39.95}, {99.95, 31.0}, {60.05, 31.0}, {82.0, 22.05}};
  std::vector<models::RangeBearing> out;
  for (int i = 0; i < 35; ++i) out.emplace_back(i + 1, Eigen::Vector2d(p[i][0], p[i][1]));
  return out;
}

filter::MeasurementNoise<2> lrf_noise() {
  const double sb = 0.5 * filter::kPi / 180.0;
  filter::Covariance<2> R0;
  R0 << 0.02 * 0.02, 0.3 * 0.02 * sb, 0.3 * 0.02 * sb, sb * sb;
  return filter::MeasurementNoise<2>::linear(R0, filter::Vector<2>(0.01, 0.0));
}

// A scan from pose x: the `visible` nearest landmarks within 15 m and a 270 deg field of view
// (a stand-in for walls hiding the rest), range-bearing noise of the LRF's design, and
// `false_count` false detections uniform in range and field of view.
std::vector<ScanObservation> scan_from(const filter::State<3>& x,
                                       const std::vector<models::RangeBearing>& lms,
                                       bool known_ids, int visible, int false_count,
                                       std::mt19937_64& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double sb = 0.5 * filter::kPi / 180.0;
  std::vector<std::pair<double, int>> seen;
  for (int j = 0; j < static_cast<int>(lms.size()); ++j) {
    const auto z = lms[static_cast<std::size_t>(j)].h(x);
    if (z[0] < 15.0 && std::fabs(z[1]) < 0.75 * filter::kPi) seen.push_back({z[0], j});
  }
  std::sort(seen.begin(), seen.end());
  std::vector<ScanObservation> out;
  for (int k = 0; k < static_cast<int>(seen.size()) && k < visible; ++k) {
    const auto& lm = lms[static_cast<std::size_t>(seen[static_cast<std::size_t>(k)].second)];
    const auto z = lm.h(x);
    const double e1 = unit(rng), e2 = unit(rng);
    out.push_back({z[0] + (0.02 + 0.01 * z[0]) * e1,
                   filter::wrap_angle(z[1] + sb * (0.3 * e1 + std::sqrt(1 - 0.09) * e2)),
                   known_ids ? lm.id() : -1});
  }
  for (int k = 0; k < false_count; ++k) {
    out.push_back({0.5 + 14.5 * uniform(rng), 1.5 * filter::kPi * (uniform(rng) - 0.5), -1});
  }
  return out;
}

struct Tally {
  int found = 0, correct = 0, wrong = 0, trials = 0;
};

// Random poses in the free parts of the floor (corridor y 19..21, room S2, the hall).
filter::State<3> random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double th = filter::kPi * (2.0 * u(rng) - 1.0);
  switch (static_cast<int>(u(rng) * 3.0)) {
    case 0: return {2.0 + 96.0 * u(rng), 19.0 + 2.0 * u(rng), th};
    case 1: return {27.0 + 21.0 * u(rng), 2.0 + 14.0 * u(rng), th};
    default: return {62.0 + 36.0 * u(rng), 24.0 + 14.0 * u(rng), th};
  }
}

Tally trial_run(bool known_ids, int visible, int false_count, int trials, unsigned seed) {
  const auto lms = floor_landmarks();
  LandmarkRelocaliser reloc(lms, lrf_noise(), models::RelocaliserParams{});
  std::mt19937_64 rng(seed);
  Tally t;
  for (int i = 0; i < trials; ++i) {
    const filter::State<3> x = random_pose(rng);
    const auto scan = scan_from(x, lms, known_ids, visible, false_count, rng);
    if (static_cast<int>(scan.size()) - false_count < 4) continue;  // below min_inliers: not a test
    const auto r = reloc.relocalise(scan.data(), static_cast<int>(scan.size()));
    EXPECT_LE(r.hypotheses, reloc.params().max_hypotheses);
    ++t.trials;
    if (!r.found) continue;
    ++t.found;
    const double e = (r.x.head<2>() - x.head<2>()).norm();
    const double eth = std::fabs(filter::wrap_angle(r.x[2] - x[2]));
    if (e < 0.2 && eth < 0.02) {
      ++t.correct;
      // The covariance covers the error: full-state NEES below the 3-dof 0.9999 quantile
      // (21.1) for a P inflated 4x; it must also be symmetric positive definite.
      const filter::Vector<3> d(x[0] - r.x[0], x[1] - r.x[1], filter::wrap_angle(x[2] - r.x[2]));
      EXPECT_LT(d.dot(r.P.ldlt().solve(d)), 21.1);
      EXPECT_EQ(r.P, r.P.transpose());
    } else {
      ++t.wrong;
    }
  }
  return t;
}

// 200 random poses per case (seeded); those that see fewer than min_inliers = 4 landmarks
// (within 15 m and the field of view: about 15 % of them here) are left out. With ids every scan of
// >= 4 landmarks gives its pose: all must be found and right. Without ids a scan can be
// ambiguous in this floor (the corridor's reflectors repeat at similar spacings): it may be
// declined (then the next scan is tried), but an accepted pose must be right. Declines:
// measured 12 of the 170 poses that see 4 or more landmarks (seed 8); the test allows 25 %, so
// that only a change that makes the search much weaker fails (with ~170 trials a 25 % bound is
// ~9 binomial sigmas above the measured 7 %).
TEST(LandmarkRelocaliser, KnownIdsFindEveryPose) {
  const Tally t = trial_run(true, 6, 1, 200, 7);
  EXPECT_GT(t.trials, 120);
  EXPECT_EQ(t.found, t.trials);
  EXPECT_EQ(t.correct, t.trials);
}

TEST(LandmarkRelocaliser, UnknownIdsAcceptOnlyTheRightPose) {
  const Tally t = trial_run(false, 6, 1, 200, 8);
  RecordProperty("found", t.found);
  RecordProperty("trials", t.trials);
  EXPECT_EQ(t.wrong, 0) << "found " << t.found << " of " << t.trials;
  EXPECT_GT(t.trials, 120);
  EXPECT_GE(t.correct, 0.75 * t.trials) << "found " << t.found << " of " << t.trials;
}

TEST(LandmarkRelocaliser, DeclinesScansThatCannotFixThePose) {
  const auto lms = floor_landmarks();
  LandmarkRelocaliser reloc(lms, lrf_noise(), models::RelocaliserParams{});
  std::mt19937_64 rng(9);
  const filter::State<3> x(40.0, 20.0, 0.3);
  // Three landmarks: below min_inliers (4).
  auto scan = scan_from(x, lms, true, 3, 0, rng);
  EXPECT_FALSE(reloc.relocalise(scan.data(), static_cast<int>(scan.size())).found);
  // Only clutter.
  scan = scan_from(x, lms, false, 0, 8, rng);
  EXPECT_FALSE(reloc.relocalise(scan.data(), static_cast<int>(scan.size())).found);
  // Nothing, null, and non-finite values: no pose, no crash.
  EXPECT_FALSE(reloc.relocalise(nullptr, 5).found);
  EXPECT_FALSE(reloc.relocalise(scan.data(), 0).found);
  std::vector<ScanObservation> bad(6, {std::nan(""), 0.1, 3});
  bad[1] = {-1.0, 0.0, 4};
  bad[2] = {5.0, INFINITY, -1};
  EXPECT_FALSE(reloc.relocalise(bad.data(), static_cast<int>(bad.size())).found);
  // Ids the map does not have explain nothing.
  scan = scan_from(x, lms, true, 6, 0, rng);
  for (auto& o : scan) o.id += 1000;
  EXPECT_FALSE(reloc.relocalise(scan.data(), static_cast<int>(scan.size())).found);
}

TEST(LandmarkRelocaliser, WorkIsBoundedByTheHypothesisCap) {
  const auto lms = floor_landmarks();
  models::RelocaliserParams p;
  p.max_hypotheses = 50;
  LandmarkRelocaliser reloc(lms, lrf_noise(), p);
  std::mt19937_64 rng(10);
  // A scan with far more observations than kMaxObservations: only the first ones are used.
  auto scan = scan_from(filter::State<3>(80.0, 35.0, 1.0), lms, false, 12, 200, rng);
  const auto r = reloc.relocalise(scan.data(), static_cast<int>(scan.size()));
  EXPECT_LE(r.hypotheses, 50);
  EXPECT_EQ(r.usable, LandmarkRelocaliser::kMaxObservations);
}

}  // namespace
}  // namespace kfloc

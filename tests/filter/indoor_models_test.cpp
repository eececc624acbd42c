// Indoor models: differential-drive motion (f on arcs and lines, F and G against numeric
// differentiation, the wheel-based motion covariance), LRF range-bearing (h, H against
// numeric differentiation, bearing wrap), nearest-neighbour association.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kfloc/filter/ekf.hpp"
#include "kfloc/filter/ukf.hpp"
#include "kfloc/models/indoor.hpp"
#include "support.hpp"

namespace kfloc::models {
namespace {

using filter::Covariance;
using filter::Jacobian;
using filter::kPi;
using filter::Noise;
using filter::State;
using filter::Vector;
using filter::test::Gaussian;
using filter::test::expect_close;
using filter::test::numeric_jacobian;


OdometryNoise full_noise() {
  OdometryNoise n;
  n.wheel_sigma = 0.02;
  n.wheel_correlation = 0.3;
  n.per_metre << 1e-5, 2e-6, 2e-6, 4e-5;
  n.per_second << 1e-6, 0.0, 0.0, 1e-6;
  return n;
}

// Inputs that cover straight lines, the series branch of k(a), gentle and sharp turns,
// reversing and turning on the spot.
std::vector<OdometryIncrement> inputs() {
  return {{0.5, 0.0}, {0.3, 2e-4}, {0.3, -8e-4}, {0.4, 0.05}, {0.2, -0.9},
          {-0.3, 0.4}, {0.0, 0.6}, {1.5, 2.5}};
}

TEST(RangeBearing, PredictedBearingIsWrappedAcrossThePiCut) {
  // Heading -3 rad, landmark at world angle 3 rad: the raw difference is 6 rad; the predicted
  // bearing (published as INNOV's zhat) is its wrapped value 6 - 2 pi, never outside (-pi, pi].
  const RangeBearing lm(0, Eigen::Vector2d(5.0 * std::cos(3.0), 5.0 * std::sin(3.0)));
  const Vector<2> zhat = lm.h(State<3>(0.0, 0.0, -3.0));
  EXPECT_NEAR(zhat[0], 5.0, 1e-12);
  EXPECT_NEAR(zhat[1], 6.0 - 2.0 * kPi, 1e-12);
}

TEST(DiffDriveProcess, StraightLineAndTurnOnTheSpot) {
  const DiffDriveProcess p(0.5);
  const State<3> x(2.0, 3.0, kPi / 3);
  const State<3> y = p.f(x, {1.0, 0.0}, Noise<2>::Zero(), 0.02);
  EXPECT_NEAR(y[0], 2.0 + std::cos(kPi / 3), 1e-15);
  EXPECT_NEAR(y[1], 3.0 + std::sin(kPi / 3), 1e-15);
  EXPECT_NEAR(y[2], kPi / 3, 1e-15);
  const State<3> z = p.f(x, {0.0, 0.7}, Noise<2>::Zero(), 0.02);
  EXPECT_NEAR((z.head<2>() - x.head<2>()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(z[2], kPi / 3 + 0.7, 1e-15);
}

TEST(DiffDriveProcess, StepsFollowTheCircleExactly) {
  // Constant wheel speeds drive a circle of radius R = ds / dth; the arc update is exact, so
  // 100 steps of a quarter-turn in total land on the circle, at the right place, for any step.
  const DiffDriveProcess p(0.5);
  const double radius = 4.0, turn = kPi / 2;
  for (const int steps : {1, 7, 100}) {
    State<3> x(0.0, 0.0, 0.0);
    const OdometryIncrement u{radius * turn / steps, turn / steps};
    for (int k = 0; k < steps; ++k) x = p.f(x, u, Noise<2>::Zero(), 0.02);
    EXPECT_NEAR(x[0], radius, 1e-12) << steps;
    EXPECT_NEAR(x[1], radius, 1e-12) << steps;
    EXPECT_NEAR(x[2], turn, 1e-12) << steps;
  }
}

TEST(DiffDriveProcess, ChordFactorSeriesJoinsTheClosedForm) {
  for (const double a : {9.99e-4, -9.99e-4}) {
    const double closed = std::sin(0.5 * a) / (0.5 * a);
    EXPECT_NEAR(DiffDriveProcess::chord_factor(a), closed, 1e-15);
    const double dclosed = (std::cos(0.5 * a) - closed) / a;
    EXPECT_NEAR(DiffDriveProcess::chord_factor_derivative(a), dclosed, 1e-9);
  }
  EXPECT_NEAR(DiffDriveProcess::chord_factor(1.001e-3), 1.0 - 1.001e-6 * 1.001 / 24.0, 1e-15);
}

TEST(DiffDriveProcess, JacobiansMatchNumericDifferentiation) {
  const DiffDriveProcess p(0.5, full_noise());
  Gaussian g(61);
  for (const auto& u : inputs()) {
    for (int k = 0; k < 5; ++k) {
      const State<3> x(40.0 * g.uniform(), 30.0 * g.uniform(), kPi * (2.0 * g.uniform() - 1.0));
      const auto fx = [&](const Vector<3>& s) {
        return Vector<3>(p.f(s, u, Noise<2>::Zero(), 0.02));
      };
      expect_close(p.F(x, u, 0.02), numeric_jacobian<3, 3>(fx, x));
      const auto fw = [&](const Vector<2>& w) { return Vector<3>(p.f(x, u, w, 0.02)); };
      expect_close(p.G(x, u, 0.02), numeric_jacobian<3, 2>(fw, Vector<2>::Zero()));
    }
  }
}

// The EKF propagates P with the model's structured F P F'; it must equal the dense product.
TEST(DiffDriveProcess, StructuredCovariancePropagationEqualsDenseProduct) {
  static_assert(filter::has_covariance_propagation_v<DiffDriveProcess>);
  const DiffDriveProcess p(0.5, full_noise());
  Gaussian g(62);
  for (const auto& u : inputs()) {
    const State<3> x(40.0 * g.uniform(), 30.0 * g.uniform(), kPi * (2.0 * g.uniform() - 1.0));
    Covariance<3> A;
    for (int i = 0; i < 9; ++i) A(i / 3, i % 3) = g.normal();
    const Covariance<3> P = A * A.transpose() + Covariance<3>::Identity() * 0.1;
    Covariance<3> structured;
    p.propagate_covariance(x, P, u, 0.02, structured);
    const Covariance<3> dense = p.F(x, u, 0.02) * P * p.F(x, u, 0.02).transpose();
    EXPECT_LT((structured - dense).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff());
  }
}

TEST(DiffDriveProcess, InputFromTheWheels) {
  const DiffDriveProcess p(0.5);
  const auto u = p.from_wheels(0.10, 0.12);
  EXPECT_NEAR(u.ds, 0.11, 1e-15);
  EXPECT_NEAR(u.dth, 0.04, 1e-15);
}

TEST(DiffDriveProcess, MotionCovarianceIsTheWheelNoiseMappedToTheIncrement) {
  const OdometryNoise n = full_noise();
  const DiffDriveProcess p(0.5, n);
  const double dl = 0.10, dr = 0.12, dt = 0.02;
  const auto u = p.from_wheels(dl, dr);
  const double k2 = n.wheel_sigma * n.wheel_sigma;
  Covariance<2> wheels;
  wheels << k2 * dl, n.wheel_correlation * k2 * std::sqrt(dl * dr),
      n.wheel_correlation * k2 * std::sqrt(dl * dr), k2 * dr;
  Jacobian<2, 2> J;
  J << 0.5, 0.5, -2.0, 2.0;
  const Covariance<2> expected = J * wheels * J.transpose() + u.ds * n.per_metre +
                                 dt * n.per_second +
                                 DiffDriveProcess::kFloor * Covariance<2>::Identity();
  expect_close(p.noise_covariance(State<3>::Zero(), u, dt), expected, 1e-15);

  // Monte Carlo: sample the wheel errors, form (ds, dth), compare the sample covariance.
  // 200000 samples: the relative sd of a sample variance is sqrt(2/n) = 0.3 %; 2 % is > 6 sd.
  OdometryNoise wheels_only;
  wheels_only.wheel_sigma = n.wheel_sigma;
  wheels_only.wheel_correlation = n.wheel_correlation;
  const DiffDriveProcess pw(0.5, wheels_only);
  const Covariance<2> Q = pw.noise_covariance(State<3>::Zero(), u, dt);
  Gaussian g(62);
  Covariance<2> S = Covariance<2>::Zero();
  const int samples = 200000;
  for (int i = 0; i < samples; ++i) {
    const Vector<2> e = g.sample<2>(wheels);
    const auto v = pw.from_wheels(dl + e[0], dr + e[1]);
    const Vector<2> d(v.ds - u.ds, v.dth - u.dth);
    S += d * d.transpose() / samples;
  }
  EXPECT_NEAR(S(0, 0) / Q(0, 0), 1.0, 0.02);
  EXPECT_NEAR(S(1, 1) / Q(1, 1), 1.0, 0.02);
  const double rho_q = Q(0, 1) / std::sqrt(Q(0, 0) * Q(1, 1));
  const double rho_s = S(0, 1) / std::sqrt(S(0, 0) * S(1, 1));
  EXPECT_NEAR(rho_s, rho_q, 0.01);  // sd of a sample correlation: (1 - rho^2)/sqrt(n) < 0.003
}

TEST(DiffDriveProcess, TurningGivesAnOffDiagonalTermThatDiagonalDrops) {
  OdometryNoise n;
  n.wheel_sigma = 0.01;
  const DiffDriveProcess full(0.5, n);
  n.diagonal = true;
  const DiffDriveProcess diag(0.5, n);
  const auto left_turn = full.from_wheels(0.10, 0.12);
  const Covariance<2> Q = full.noise_covariance(State<3>::Zero(), left_turn, 0.02);
  // kw^2 (|dr| - |dl|) / (2 b) with independent wheels.
  EXPECT_NEAR(Q(0, 1), 1e-4 * 0.02 / 1.0, 1e-15);
  EXPECT_EQ(Q(0, 1), Q(1, 0));
  const Covariance<2> D = diag.noise_covariance(State<3>::Zero(), left_turn, 0.02);
  EXPECT_EQ(D(0, 1), 0.0);
  EXPECT_EQ(D(1, 0), 0.0);
  EXPECT_EQ(D(0, 0), Q(0, 0));
  EXPECT_EQ(D(1, 1), Q(1, 1));
  // Straight: no cross term.
  EXPECT_NEAR(full.noise_covariance(State<3>::Zero(), {0.1, 0.0}, 0.02)(0, 1), 0.0, 1e-18);
}

TEST(DiffDriveProcess, AtRestTheCovarianceStaysPositiveDefinite) {
  const DiffDriveProcess p(0.5);
  const Covariance<2> Q = p.noise_covariance(State<3>::Zero(), {0.0, 0.0}, 0.02);
  EXPECT_TRUE(filter::detail::is_positive_definite<2>(Q));
  // And the augmented UKF can predict with it.
  filter::Ukf<DiffDriveProcess> ukf;
  ASSERT_TRUE(ukf.initialize(State<3>(1, 2, 0.3), Covariance<3>::Identity() * 0.01));
  EXPECT_EQ(ukf.predict(p, {0.0, 0.0}, 0.02), filter::PredictStatus::Ok);
  EXPECT_LT((ukf.state() - State<3>(1, 2, 0.3)).norm(), 1e-12);
}

// Extrapolated steps add the unknown-acceleration term a^2 (T2^4 - T1^4) / 4 and, beyond
// stale_after, the unknown-speed term v^2 ((T2 - T0)^2 - (T1 - T0)^2); steps split anywhere
// add up to the same total, and a covered step (T1 = T2 = 0) adds nothing.
TEST(DiffDriveProcess, ExtrapolatedMotionGrowsTheNoiseWithTheTimeSinceOdometry) {
  OdometryNoise n;
  n.extrapolation_acceleration = 0.2;
  n.extrapolation_angular_acceleration = 0.5;
  n.stale_after = 0.5;
  n.stale_speed = 0.8;
  n.stale_turn_rate = 0.7;
  const DiffDriveProcess p(0.5, n);
  const State<3> x = State<3>::Zero();
  const OdometryIncrement covered{0.1, 0.02};
  const Covariance<2> base = p.noise_covariance(x, covered, 0.1);
  const auto extra = [&](double t1, double t2) {
    OdometryIncrement u = covered;
    u.extrapolated_from = t1;
    u.extrapolated_to = t2;
    return Covariance<2>(p.noise_covariance(x, u, 0.1) - base);
  };
  const Covariance<2> whole = extra(0.0, 1.5);
  EXPECT_NEAR(whole(0, 0), 0.04 * std::pow(1.5, 4) / 4 + 0.64 * 1.0, 1e-12);
  EXPECT_NEAR(whole(1, 1), 0.25 * std::pow(1.5, 4) / 4 + 0.49 * 1.0, 1e-12);
  EXPECT_EQ(whole(0, 1), 0.0);
  expect_close(Covariance<2>(extra(0.0, 0.3) + extra(0.3, 0.9) + extra(0.9, 1.5)), whole, 1e-12);
  EXPECT_NEAR(extra(0.0, 0.4)(0, 0), 0.04 * std::pow(0.4, 4) / 4, 1e-15);  // before stale
}

TEST(DiffDriveProcess, UkfAndEkfAgreeOnShortSteps) {
  // Over one 20 ms step the motion is nearly linear: the augmented UKF and the EKF's
  // F P F' + G Q G' agree to second order.
  const DiffDriveProcess p(0.5, full_noise());
  filter::Ekf<DiffDriveProcess> ekf;
  filter::Ukf<DiffDriveProcess> ukf;
  const State<3> x0(10, 5, 2.9);
  const Covariance<3> P0 = (Covariance<3>() << 0.01, 0.002, 0.0, 0.002, 0.02, 0.001, 0.0,
                            0.001, 1e-4).finished();
  ASSERT_TRUE(ekf.initialize(x0, P0));
  ASSERT_TRUE(ukf.initialize(x0, P0));
  const OdometryIncrement u{0.016, 0.01};
  ASSERT_EQ(ekf.predict(p, u, 0.02), filter::PredictStatus::Ok);
  ASSERT_EQ(ukf.predict(p, u, 0.02), filter::PredictStatus::Ok);
  EXPECT_LT((ekf.state() - ukf.state()).norm(), 1e-5);
  EXPECT_LT((ekf.covariance() - ukf.covariance()).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(RangeBearing, PredictsRangeAndBearingInTheRobotFrame) {
  const RangeBearing lm(7, Eigen::Vector2d(13.0, 24.0));
  // Robot at (10, 20) heading north (+y): the landmark is 3 m right (east), 4 m ahead.
  const Vector<2> z = lm.h(State<3>(10.0, 20.0, kPi / 2));
  EXPECT_NEAR(z[0], 5.0, 1e-15);
  EXPECT_NEAR(z[1], -std::atan2(3.0, 4.0), 1e-15);  // clockwise: negative
  EXPECT_NEAR(lm.distance(State<3>(10.0, 20.0, 1.0)), 5.0, 1e-15);
  EXPECT_EQ(lm.id(), 7);
  // Behind the robot: bearing near +-pi, wrapped into (-pi, pi].
  const Vector<2> b = lm.h(State<3>(14.0, 24.0 + 1e-9, 0.0));
  EXPECT_NEAR(std::abs(b[1]), kPi, 1e-8);
  EXPECT_LE(b[1], kPi);
  EXPECT_GT(b[1], -kPi);
}

TEST(RangeBearing, JacobianMatchesNumericDifferentiation) {
  Gaussian g(63);
  for (int k = 0; k < 40; ++k) {
    const RangeBearing lm(1, Eigen::Vector2d(100.0 * g.uniform(), 40.0 * g.uniform()));
    // Keep the bearing away from the +-pi cut, where a central difference straddles the wrap.
    State<3> x(100.0 * g.uniform(), 40.0 * g.uniform(), 0.0);
    const Eigen::Vector2d d = lm.landmark() - x.head<2>();
    if (d.norm() < 0.5) continue;
    x[2] = std::atan2(d.y(), d.x()) - 2.5 * (2.0 * g.uniform() - 1.0);
    const auto h = [&](const Vector<3>& s) { return lm.h(s); };
    expect_close(lm.H(x), numeric_jacobian<2, 3>(h, x));
  }
}

TEST(RangeBearing, BearingResidualWrapsAroundPi) {
  const Vector<2> r = RangeBearing::residual(Vector<2>(5.0, kPi - 0.01), Vector<2>(4.9, -kPi + 0.01));
  EXPECT_NEAR(r[0], 0.1, 1e-12);
  EXPECT_NEAR(r[1], -0.02, 1e-12);
  EXPECT_TRUE(RangeBearing::is_angle(1));
  EXPECT_FALSE(RangeBearing::is_angle(0));
}

TEST(RangeBearing, AdaptiveNoiseKeepsTheRangeBearingCorrelation) {
  const double sr = 0.02, sb = 0.5 * kPi / 180.0, rho = 0.3;
  Covariance<2> R0;
  R0 << sr * sr, rho * sr * sb, rho * sr * sb, sb * sb;
  const auto noise = filter::MeasurementNoise<2>::linear(R0, Vector<2>(0.01, 0.0));
  const RangeBearing lm(1, Eigen::Vector2d(20.0, 0.0));
  const Covariance<2> R = noise.covariance_for(lm, State<3>(0.0, 0.0, 0.0));
  const double sr20 = 0.02 + 0.01 * 20.0;
  EXPECT_NEAR(std::sqrt(R(0, 0)), sr20, 1e-15);
  EXPECT_NEAR(std::sqrt(R(1, 1)), sb, 1e-15);
  EXPECT_NEAR(R(0, 1) / (sr20 * sb), rho, 1e-12);
}

class Association : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int i = 0; i < 6; ++i) {
      landmarks.emplace_back(10 + i, Eigen::Vector2d(5.0 * i, 4.0 + (i % 2) * 3.0));
    }
    Covariance<2> R0;
    R0 << 0.05 * 0.05, 0.0, 0.0, 0.01 * 0.01;
    noise = filter::MeasurementNoise<2>::linear(R0, Vector<2>(0.01, 0.0));
    x = State<3>(12.0, 1.0, 0.4);
    P = Covariance<3>(Eigen::Vector3d(0.04, 0.04, 0.001).asDiagonal());
  }
  std::vector<RangeBearing> landmarks;
  filter::MeasurementNoise<2> noise =
      filter::MeasurementNoise<2>::fixed(Covariance<2>::Identity());
  filter::ChiSquareGate<2> gate = filter::ChiSquareGate<2>(0.999);
  State<3> x;
  Covariance<3> P;
};

TEST_F(Association, NearestNeighbourFindsTheObservedLandmark) {
  filter::Ekf<DiffDriveProcess> ekf;
  filter::Ukf<DiffDriveProcess> ukf;
  ASSERT_TRUE(ekf.initialize(x, P));
  ASSERT_TRUE(ukf.initialize(x, P));
  Gaussian g(64);
  for (std::size_t j = 0; j < landmarks.size(); ++j) {
    // The observation a robot 0.1 m off the estimate would make, with noise.
    const State<3> truth(x[0] + 0.1, x[1] - 0.05, x[2] + 0.01);
    Vector<2> z = landmarks[j].h(truth);
    z[0] += 0.02 * g.normal();
    const auto a = nearest_landmark(ekf, landmarks.data(), landmarks.size(), z, noise, gate);
    EXPECT_EQ(a.index, static_cast<int>(j));
    EXPECT_GE(a.in_gate, 1);
    EXPECT_TRUE(a.innovation.passes_gate());
    const auto b = nearest_landmark(ukf, landmarks.data(), landmarks.size(), z, noise, gate);
    EXPECT_EQ(b.index, static_cast<int>(j));
  }
}

TEST_F(Association, FalseDetectionsFarFromEveryLandmarkAreUnassociable) {
  filter::Ekf<DiffDriveProcess> ekf;
  ASSERT_TRUE(ekf.initialize(x, P));
  // A reflection from the point (14, 2): the nearest landmark, (10, 4), is 4.5 m from it,
  // with a pose known to 0.2 m and 0.03 rad: far outside the 0.999 gate for every landmark.
  const Eigen::Vector2d d = Eigen::Vector2d(14.0, 2.0) - x.head<2>();
  const Vector<2> z(d.norm(), std::atan2(d.y(), d.x()) - x[2]);
  const auto a = nearest_landmark(ekf, landmarks.data(), landmarks.size(), z, noise, gate);
  EXPECT_EQ(a.index, -1);
  EXPECT_GE(a.best, 0);  // the nearest candidate is still reported, with its innovation
  EXPECT_TRUE(a.innovation.valid());
  EXPECT_FALSE(a.innovation.passes_gate());
  EXPECT_EQ(a.in_gate, 0);
}

TEST_F(Association, AnUncertainPoseMakesTheChoiceAmbiguous) {
  filter::Ekf<DiffDriveProcess> ekf;
  ASSERT_TRUE(ekf.initialize(x, Covariance<3>(Eigen::Vector3d(100.0, 100.0, 1.0).asDiagonal())));
  const Vector<2> z = landmarks[2].h(x);
  const auto a = nearest_landmark(ekf, landmarks.data(), landmarks.size(), z, noise, gate);
  EXPECT_EQ(a.index, 2);  // still the closest in Mahalanobis distance
  EXPECT_GT(a.in_gate, 1);
}

}  // namespace
}  // namespace kfloc::models

// Underwater models: Jacobians against numeric differentiation, the discretised Q against
// numeric integration of the continuous model, measurement-noise policies, trilateration.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "kfloc/filter/measurement_noise.hpp"
#include "kfloc/models/underwater.hpp"
#include "support.hpp"

namespace kfloc::models {
namespace {

using filter::Covariance;
using filter::Jacobian;
using filter::State;
using filter::Vector;
using filter::test::Gaussian;
using filter::test::expect_close;
using filter::test::numeric_jacobian;


State<6> random_state(Gaussian& g) {
  State<6> x;
  for (int i = 0; i < 6; ++i) x[i] = (i < 3 ? 50.0 : 1.5) * g.normal();
  return x;
}

Attitude random_attitude(Gaussian& g) {
  Attitude a;
  a.roll = 0.3 * g.normal();
  a.pitch = 0.3 * g.normal();
  a.yaw = 3.0 * (2.0 * g.uniform() - 1.0);
  a.covariance = Eigen::Vector3d(1e-4, 2e-4, 5e-4).asDiagonal();
  return a;
}

TEST(Rotation, IsProperAndFollowsNedConvention) {
  Gaussian g(1);
  for (int k = 0; k < 20; ++k) {
    const Attitude a = random_attitude(g);
    const Eigen::Matrix3d R = body_to_world(a.roll, a.pitch, a.yaw);
    EXPECT_TRUE((R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-14));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    const RotationFactors f = rotation_factors(a.roll, a.pitch, a.yaw);
    EXPECT_LT((R - f.z * f.y * f.x).cwiseAbs().maxCoeff(), 1e-15);  // multiplied out right
  }
  // Heading east (yaw = +90 deg): body forward is world east.
  const Eigen::Vector3d v = body_to_world(0, 0, filter::kPi / 2) * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(v.isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  // Nose up (pitch > 0): forward velocity climbs, i.e. negative down component.
  EXPECT_LT((body_to_world(0, 0.2, 0) * Eigen::Vector3d::UnitX()).z(), 0.0);
}

TEST(Rotation, AttitudeInputCachesItsRotationPerAngles) {
  Attitude a;
  EXPECT_TRUE(a.rotation().isIdentity());
  a.yaw = 0.3;
  EXPECT_TRUE(a.rotation() == body_to_world(0, 0, 0.3));
  a.roll = -0.1;
  a.pitch = 0.2;
  EXPECT_TRUE(a.rotation() == body_to_world(-0.1, 0.2, 0.3));
  const Attitude copy = a;
  a.yaw = 1.0;
  EXPECT_TRUE(copy.rotation() == body_to_world(-0.1, 0.2, 0.3));
  EXPECT_TRUE(a.rotation() == body_to_world(-0.1, 0.2, 1.0));
  a.pitch = NAN;
  EXPECT_FALSE(a.rotation().allFinite());  // a bad input propagates (and is then rejected)
}

TEST(Rotation, AttitudeJacobianMatchesNumeric) {
  Gaussian g(2);
  for (int k = 0; k < 20; ++k) {
    const Attitude a = random_attitude(g);
    const Eigen::Vector3d v(1.2 * g.normal(), 0.5 * g.normal(), 0.3 * g.normal());
    const auto fn = [&](const Vector<3>& att) -> Vector<3> {
      return body_to_world(att[0], att[1], att[2]) * v;
    };
    const Eigen::Matrix3d Jn = numeric_jacobian<3, 3>(fn, Vector<3>(a.roll, a.pitch, a.yaw));
    expect_close(rotate_jacobian(a.roll, a.pitch, a.yaw, v), Jn);
  }
}

TEST(UnderwaterProcess, JacobianMatchesNumeric) {
  Gaussian g(3);
  const UnderwaterProcess process;
  for (int k = 0; k < 20; ++k) {
    const State<6> x = random_state(g);
    const Attitude a = random_attitude(g);
    const double dt = 0.2 * g.uniform();
    const auto fn = [&](const Vector<6>& s) -> Vector<6> { return process.f(s, a, dt); };
    expect_close(process.F(x, a, dt), numeric_jacobian<6, 6>(fn, x));
  }
}

// Q must equal int_0^dt Phi(s) L Sa L' Phi(s)' ds with Phi(s) = F(s) (constant attitude) and
// L = [0; I] the input of the white acceleration: checked by composite Simpson integration.
TEST(UnderwaterProcess, DiscreteNoiseMatchesNumericIntegration) {
  Eigen::Matrix3d Sa;
  Sa << 0.02, 0.005, 0.0, 0.005, 0.03, -0.002, 0.0, -0.002, 0.01;  // full matrix
  const UnderwaterProcess process(Sa);
  Attitude a;
  a.roll = 0.1;
  a.pitch = -0.2;
  a.yaw = 2.0;
  const double dt = 0.7;
  const State<6> x = State<6>::Zero();
  Jacobian<6, 3> L = Jacobian<6, 3>::Zero();
  L.bottomRows<3>().setIdentity();
  const int n = 200;  // even number of Simpson intervals; the integrand is a polynomial of degree 2
  Covariance<6> integral = Covariance<6>::Zero();
  for (int i = 0; i <= n; ++i) {
    const double s = dt * i / n;
    const Jacobian<6, 6> Phi = process.F(x, a, s);
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    integral += w * Phi * L * Sa * L.transpose() * Phi.transpose();
  }
  integral *= dt / (3.0 * n);
  EXPECT_TRUE(process.Q(x, a, dt).isApprox(integral, 1e-12));
}

TEST(UnderwaterProcess, AttitudeUncertaintyInflatesPositionNoiseWithSpeed) {
  const UnderwaterProcess plain(Eigen::Matrix3d::Identity() * 0.01, false);
  const UnderwaterProcess inflated(Eigen::Matrix3d::Identity() * 0.01, true);
  Attitude a;
  a.covariance = Eigen::Matrix3d::Identity() * 1e-4;
  State<6> x = State<6>::Zero();
  const double dt = 0.1;
  EXPECT_TRUE(plain.Q(x, a, dt).isApprox(inflated.Q(x, a, dt)));  // at rest: no effect
  x[3] = 2.0;  // 2 m/s forward; yaw error moves position sideways: var = 1e-4 * (2 * 0.1)^2
  const Covariance<6> dQ = inflated.Q(x, a, dt) - plain.Q(x, a, dt);
  EXPECT_NEAR(dQ(1, 1), 1e-4 * 0.04, 1e-15);
  EXPECT_NEAR(dQ(2, 2), 1e-4 * 0.04, 1e-15);  // pitch error moves it vertically
  EXPECT_NEAR(dQ(0, 0), 0.0, 1e-15);
  EXPECT_TRUE(dQ.bottomRows<3>().isZero());
}

// The turn term: Q is the white-acceleration Q of Sa + k^2 (|w|^2 I - w w'), w the body rate
// of the input; nothing at w = 0, and nothing along w (a yaw turn adds surge and sway noise).
TEST(UnderwaterProcess, TurnNoiseAddsAccelerationPerpendicularToTheRate) {
  const Eigen::Matrix3d Sa = Eigen::Matrix3d::Identity() * 1e-6;
  const double k = 0.1;
  const UnderwaterProcess plain(Sa);
  const UnderwaterProcess turning(Sa, false, SensorErrors{}, Eigen::Vector3d::Constant(k));
  Attitude a;
  a.yaw = 0.7;
  a.pitch = 0.1;
  const State<6> x = State<6>::Zero();
  const double dt = 0.05;
  EXPECT_TRUE(plain.Q(x, a, dt).isApprox(turning.Q(x, a, dt), 1e-14));  // not turning
  a.rate = Eigen::Vector3d(0.0, 0.0, 0.1);                              // 0.1 rad/s yaw rate
  Eigen::Matrix3d expected = Sa;
  expected(0, 0) += k * k * 0.01;
  expected(1, 1) += k * k * 0.01;
  EXPECT_TRUE(turning.accel_psd(a).isApprox(expected, 1e-14));
  EXPECT_TRUE(turning.Q(x, a, dt).isApprox(UnderwaterProcess(expected).Q(x, a, dt), 1e-14));
  a.rate = Eigen::Vector3d(0.02, -0.03, 0.05);  // any rate: w is in the null space of the term
  EXPECT_NEAR(a.rate.dot((turning.accel_psd(a) - Sa) * a.rate), 0.0, 1e-18);
}

// With k per body axis the term is K (|w|^2 I - w w') K, K = diag(k): a pitch rate q puts
// k_u^2 q^2 on surge, k_w^2 q^2 on heave and nothing on sway; the term stays positive
// semi-definite (a congruence of a semi-definite matrix).
TEST(UnderwaterProcess, TurnNoisePerAxisScalesTheTermOnBothSides) {
  const Eigen::Matrix3d Sa = Eigen::Matrix3d::Identity() * 1e-6;
  const Eigen::Vector3d k(0.2, 0.15, 0.05);
  const UnderwaterProcess turning(Sa, false, SensorErrors{}, k);
  Attitude a;
  a.rate = Eigen::Vector3d(0.02, -0.03, 0.05);
  const Eigen::Vector3d& w = a.rate;
  const Eigen::Matrix3d K = k.asDiagonal();
  const Eigen::Matrix3d expected =
      Sa + K * (w.squaredNorm() * Eigen::Matrix3d::Identity() - w * w.transpose()) * K;
  EXPECT_TRUE(turning.accel_psd(a).isApprox(expected, 1e-14));
  a.rate = Eigen::Vector3d(0.0, 0.05, 0.0);  // pitching only
  EXPECT_NEAR(turning.accel_psd(a)(0, 0) - Sa(0, 0), 0.04 * 0.0025, 1e-15);
  EXPECT_NEAR(turning.accel_psd(a)(2, 2) - Sa(2, 2), 0.0025 * 0.0025, 1e-15);
  EXPECT_NEAR(turning.accel_psd(a)(1, 1) - Sa(1, 1), 0.0, 1e-18);
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(turning.accel_psd(a) - Sa)
                .eigenvalues()
                .minCoeff(),
            -1e-18);
}

TEST(UnderwaterMeasurements, JacobiansMatchNumeric) {
  Gaussian g(4);
  const Dvl dvl;
  const Depth depth;
  const RangeToBeacon range(Eigen::Vector3d(10.0, -20.0, 2.0));
  for (int k = 0; k < 20; ++k) {
    const State<6> x = random_state(g);
    expect_close(dvl.H(x), numeric_jacobian<3, 6>([&](const Vector<6>& s) { return dvl.h(s); }, x));
    expect_close(depth.H(x),
                 numeric_jacobian<1, 6>([&](const Vector<6>& s) { return depth.h(s); }, x));
    expect_close(range.H(x),
                 numeric_jacobian<1, 6>([&](const Vector<6>& s) { return range.h(s); }, x));
    EXPECT_DOUBLE_EQ(range.distance(x), range.h(x)[0]);
  }
  // At the beacon itself the direction is undefined: no information, no NaN.
  State<6> at = State<6>::Zero();
  at.head<3>() = range.beacon();
  EXPECT_TRUE(range.H(at).isZero());
}

SensorErrors test_sensor_errors() {
  SensorErrors e;
  e.dvl(0) = {0.02, 0.5};
  e.dvl(1) = {0.03, 1.0};
  e.dvl(2) = {0.01, 2.0};
  e.depth() = {0.05, 0.5};
  e.range() = {0.2, 10.0};
  return e;
}

State<11> random_state_with_errors(Gaussian& g) {
  State<11> x;
  x.head<6>() = random_state(g);
  for (int i = 6; i < 11; ++i) x[i] = 0.1 * g.normal();
  return x;
}

// F and the three measurement Jacobians of an underwater model with N states against
// central differences at x.
template <int N>
void expect_jacobians_match_numeric(const UnderwaterProcessT<N>& process, const DvlT<N>& dvl,
                                    const DepthT<N>& depth, const RangeToBeaconT<N>& range,
                                    const State<N>& x, const Attitude& a, double dt) {
  const auto fn = [&](const Vector<N>& s) -> Vector<N> { return process.f(s, a, dt); };
  expect_close(process.F(x, a, dt), numeric_jacobian<N, N>(fn, x));
  expect_close(dvl.H(x), numeric_jacobian<3, N>([&](const Vector<N>& s) { return dvl.h(s); }, x));
  expect_close(depth.H(x),
               numeric_jacobian<1, N>([&](const Vector<N>& s) { return depth.h(s); }, x));
  expect_close(range.H(x),
               numeric_jacobian<1, N>([&](const Vector<N>& s) { return range.h(s); }, x));
}

TEST(UnderwaterSensorErrors, JacobiansMatchNumeric) {
  Gaussian g(5);
  const UnderwaterSensorErrorProcess process(Eigen::Matrix3d::Identity() * 0.01, true,
                                             test_sensor_errors());
  const DvlT<11> dvl;
  const DepthT<11> depth;
  const RangeToBeaconT<11> range(Eigen::Vector3d(10.0, -20.0, 2.0));
  for (int k = 0; k < 20; ++k) {
    const State<11> x = random_state_with_errors(g);
    const Attitude a = random_attitude(g);
    const double dt = 0.2 * g.uniform();
    expect_jacobians_match_numeric(process, dvl, depth, range, x, a, dt);
    // The sensor errors add to what the sensors see; the vehicle part is the 6-state model's.
    EXPECT_NEAR(range.h(x)[0], range.distance(x) + x[uw::kBr], 1e-12);
    EXPECT_NEAR(depth.h(x)[0], x[uw::kD] + x[uw::kBd], 1e-15);
    EXPECT_TRUE(dvl.h(x).isApprox(x.segment<3>(uw::kU) + x.segment<3>(uw::kBu)));
    const UnderwaterProcess vehicle(Eigen::Matrix3d::Identity() * 0.01, true);
    const State<6> x6 = x.head<6>();
    EXPECT_TRUE(process.f(x, a, dt).head<6>().isApprox(vehicle.f(x6, a, dt)));
    const Covariance<11> Q = process.Q(x, a, dt);
    EXPECT_TRUE(Q.topLeftCorner(6, 6).isApprox(vehicle.Q(x6, a, dt)));
    EXPECT_TRUE(Q.bottomLeftCorner(5, 6).isZero());
  }
}

// The EKF propagates P with the model's structured F P F'; it must equal the dense product,
// for both state sizes and for dt that changes between calls (the decay factors are cached
// per dt).
template <int N>
void expect_structured_propagation_equals_dense(Gaussian& g, const UnderwaterProcessT<N>& process) {
  for (int k = 0; k < 20; ++k) {
    Jacobian<N, N> A;
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) A(i, j) = g.normal();
    }
    const Covariance<N> P = A * A.transpose() + Covariance<N>::Identity();
    const Attitude a = random_attitude(g);
    const double dt = k % 2 == 0 ? 0.01 : 0.2 * g.uniform();
    // F depends on the state at N = 14 (velocity and attitude errors): a random one.
    State<N> x;
    for (int i = 0; i < N; ++i) x[i] = (i >= uw::kSensorErrorStateDim ? 0.02 : 1.0) * g.normal();
    const Jacobian<N, N> F = process.F(x, a, dt);
    Covariance<N> structured;
    process.propagate_covariance(x, P, a, dt, structured);
    const Covariance<N> dense = F * P * F.transpose();
    // The lower triangle: the propagation leaves the upper one unspecified (the filters'
    // prediction reads the lower one).
    const Covariance<N> difference = (structured - dense).template triangularView<Eigen::Lower>();
    EXPECT_LT(difference.cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff()) << k;
    if constexpr (N >= uw::kSensorErrorStateDim) {
      for (int i = 0; i < uw::error_terms(N); ++i) {
        EXPECT_DOUBLE_EQ(F(uw::kBu + i, uw::kBu + i),
                         std::exp(-dt / process.sensor_errors().terms[static_cast<std::size_t>(i)].tau));
      }
    }
  }
}

SensorErrors test_attitude_errors() {
  SensorErrors e = test_sensor_errors();
  e.attitude(0) = {0.01, 30.0};
  e.attitude(1) = {0.02, 60.0};
  e.attitude(2) = {0.03, 90.0};
  return e;
}

State<14> random_state_with_attitude_errors(Gaussian& g) {
  State<14> x;
  x.head<11>() = random_state_with_errors(g);
  for (int i = 11; i < 14; ++i) x[i] = 0.02 * g.normal();
  return x;
}

TEST(UnderwaterAttitudeErrors, JacobiansMatchNumericAndTheVehicleMovesWithTheTrueAttitude) {
  Gaussian g(6);
  const UnderwaterAttitudeErrorProcess process(Eigen::Matrix3d::Identity() * 0.01, false,
                                               test_attitude_errors());
  const UnderwaterSensorErrorProcess eleven(Eigen::Matrix3d::Identity() * 0.01, false,
                                            test_sensor_errors());
  const DvlT<14> dvl;
  const DepthT<14> depth;
  const RangeToBeaconT<14> range(Eigen::Vector3d(10.0, -20.0, 2.0));
  for (int k = 0; k < 20; ++k) {
    const State<14> x = random_state_with_attitude_errors(g);
    const Attitude a = random_attitude(g);
    const double dt = 0.2 * g.uniform();
    expect_jacobians_match_numeric(process, dvl, depth, range, x, a, dt);
    // e = AHRS reading - true attitude: the position moves with R(reading - e) v, to first
    // order in e (|e| ~ 0.02 rad here: the second-order remainder is below 1e-3 of the step).
    const State<14> next = process.f(x, a, dt);
    const Eigen::Vector3d v = x.segment<3>(uw::kU);
    const Eigen::Vector3d exact_step =
        body_to_world(a.roll - x[uw::kEr], a.pitch - x[uw::kEp], a.yaw - x[uw::kEy]) * v * dt;
    EXPECT_LT((next.head<3>() - x.head<3>() - exact_step).norm(), 2e-3 * v.norm() * dt + 1e-15);
    // Without attitude error it is the 11-state model; the errors decay with their own tau.
    State<14> no_error = x;
    no_error.tail<3>().setZero();
    const State<11> x11 = x.head<11>();
    EXPECT_TRUE(process.f(no_error, a, dt).head<11>().isApprox(eleven.f(x11, a, dt), 1e-14));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(next[uw::kEr + i], x[uw::kEr + i] *
                  std::exp(-dt / test_attitude_errors().terms[static_cast<std::size_t>(5 + i)].tau), 1e-15);
    }
    // No sensor sees the attitude error directly.
    EXPECT_TRUE(dvl.H(x).rightCols<3>().isZero());
    EXPECT_TRUE(range.H(x).rightCols<3>().isZero());
  }
}

SensorErrors test_two_depth_errors() {
  SensorErrors e = test_attitude_errors();
  e.second_depth() = {0.005, 2.5};
  return e;
}

// The 15-state model is the 14-state one with a second depth error: the depth sees both, the
// second decays with its own tau and adds its own Q, and nothing else moves.
TEST(UnderwaterTwoDepthErrors, TheDepthSeesBothErrorsAndTheRestIsThe14StateModel) {
  Gaussian g(7);
  const UnderwaterTwoDepthErrorProcess process(Eigen::Matrix3d::Identity() * 0.01, false,
                                               test_two_depth_errors());
  const UnderwaterAttitudeErrorProcess fourteen(Eigen::Matrix3d::Identity() * 0.01, false,
                                                test_attitude_errors());
  const DvlT<15> dvl;
  const DepthT<15> depth;
  const RangeToBeaconT<15> range(Eigen::Vector3d(10.0, -20.0, 2.0));
  for (int k = 0; k < 20; ++k) {
    State<15> x;
    x.head<14>() = random_state_with_attitude_errors(g);
    x[uw::kBd2] = 0.005 * g.normal();
    const Attitude a = random_attitude(g);
    const double dt = 0.2 * g.uniform();
    expect_jacobians_match_numeric(process, dvl, depth, range, x, a, dt);
    EXPECT_NEAR(depth.h(x)[0], x[uw::kD] + x[uw::kBd] + x[uw::kBd2], 1e-15);
    EXPECT_DOUBLE_EQ(dvl.H(x)(0, uw::kBd2), 0.0);
    EXPECT_DOUBLE_EQ(range.H(x)(0, uw::kBd2), 0.0);

    const State<14> x14 = x.head<14>();
    const State<15> next = process.f(x, a, dt);
    EXPECT_TRUE(next.head<14>().isApprox(fourteen.f(x14, a, dt), 1e-14));
    const double phi = std::exp(-dt / 2.5);
    EXPECT_NEAR(next[uw::kBd2], x[uw::kBd2] * phi, 1e-18);
    const Covariance<15> Q = process.Q(x, a, dt);
    EXPECT_TRUE(Q.topLeftCorner(14, 14).isApprox(fourteen.Q(x14, a, dt), 1e-14));
    EXPECT_NEAR(Q(uw::kBd2, uw::kBd2), 0.005 * 0.005 * (1.0 - phi * phi), 1e-18);
    EXPECT_TRUE(Q.row(uw::kBd2).head<14>().isZero());
  }
}

// The DVL's distance for a speed-dependent noise is the body speed.
TEST(UnderwaterMeasurements, DvlDistanceIsTheSpeed) {
  State<11> x = State<11>::Zero();
  x.segment<3>(uw::kU) << 1.0, -2.0, 2.0;
  x.segment<3>(uw::kBu) << 5.0, 5.0, 5.0;  // the error state is not speed
  EXPECT_DOUBLE_EQ(DvlT<11>().distance(x), 3.0);
  const auto noise = filter::MeasurementNoise<3>::quadratic(Covariance<3>::Identity() * 0.0085 * 0.0085,
                                                            Vector<3>::Constant(0.0053));
  EXPECT_NEAR(noise.covariance_for(DvlT<11>(), x)(0, 0), 0.0085 * 0.0085 + 0.0159 * 0.0159, 1e-15);
}

// The USBL fix's R is the (range, azimuth, elevation) noise carried through the spherical
// to NED map at the predicted position: J Sigma J' with J the numeric Jacobian of that map,
// the range variance along the line of sight and the angles' across it, times the range.
TEST(UnderwaterMeasurements, UsblCovarianceIsTheSphericalNoiseThroughTheGeometry) {
  const Eigen::Vector3d transceiver(50.0, -40.0, 3.0);
  const UsblFixT<14> fix(transceiver);
  State<14> x = State<14>::Zero();
  x.head<3>() << 20.0, 35.0, 12.0;
  x.segment<3>(uw::kBu) << 1.0, 1.0, 1.0;  // the error states are not seen by a fix
  expect_close(fix.H(x), numeric_jacobian<3, 14>([&](const Vector<14>& s) { return fix.h(s); }, x));
  EXPECT_DOUBLE_EQ(fix.distance(x), (x.head<3>() - transceiver).norm());

  const auto offset = [](const Vector<3>& rae) {
    const double horizontal = rae[0] * std::cos(rae[2]);
    return Vector<3>(horizontal * std::cos(rae[1]), horizontal * std::sin(rae[1]),
                     rae[0] * std::sin(rae[2]));
  };
  const Eigen::Vector3d d = x.head<3>() - transceiver;
  const Vector<3> rae(d.norm(), std::atan2(d.y(), d.x()), std::atan2(d.z(), d.head<2>().norm()));
  ASSERT_LT((offset(rae) - d).norm(), 1e-12);
  Covariance<3> sigma;  // a full matrix: the off-diagonal terms must carry through as well
  sigma << 0.01, 1e-5, 0.0, 1e-5, 7.6e-5, 2e-6, 0.0, 2e-6, 7.6e-5;
  const Jacobian<3, 3> J = numeric_jacobian<3, 3>(offset, rae);
  const Covariance<3> R = fix.covariance(x, sigma);
  expect_close(R, J * sigma * J.transpose(), 1e-9);
  EXPECT_EQ(R, R.transpose());
  EXPECT_EQ(R.llt().info(), Eigen::Success);

  // Diagonal Sigma: the line of sight carries the range variance; across it the angle
  // variances grow with the square of the range.
  const Covariance<3> diag = Eigen::Vector3d(0.01, 7.6e-5, 7.6e-5).asDiagonal();
  const Eigen::Vector3d los = d.normalized();
  EXPECT_NEAR(los.dot(fix.covariance(x, diag) * los), 0.01, 1e-12);
  State<14> far = x;
  far.head<3>() = transceiver + 2.0 * d;
  const Eigen::Vector3d across = los.cross(Eigen::Vector3d::UnitZ()).normalized();
  EXPECT_NEAR(across.dot(fix.covariance(far, diag) * across),
              4.0 * across.dot(fix.covariance(x, diag) * across), 1e-9);
  // At the transceiver itself R stays finite and positive definite.
  State<14> at = x;
  at.head<3>() = transceiver;
  EXPECT_TRUE(fix.covariance(at, diag).allFinite());
  EXPECT_EQ(fix.covariance(at, diag).llt().info(), Eigen::Success);
}

TEST(UnderwaterProcess, StructuredCovariancePropagationEqualsDenseProduct) {
  static_assert(filter::has_covariance_propagation_v<UnderwaterProcess>);
  Gaussian g(21);
  expect_structured_propagation_equals_dense<6>(g, UnderwaterProcess(Eigen::Matrix3d::Identity() * 0.01));
  expect_structured_propagation_equals_dense<11>(
      g, UnderwaterSensorErrorProcess(Eigen::Matrix3d::Identity() * 0.01, false, test_sensor_errors()));
  expect_structured_propagation_equals_dense<14>(
      g, UnderwaterAttitudeErrorProcess(Eigen::Matrix3d::Identity() * 0.01, false, test_attitude_errors()));
  expect_structured_propagation_equals_dense<15>(
      g, UnderwaterTwoDepthErrorProcess(Eigen::Matrix3d::Identity() * 0.01, false,
                                        test_two_depth_errors()));
}

// A Gauss-Markov error started at its stationary variance keeps it over any sequence of
// steps (exact discretisation), and its autocovariance after s seconds is sigma^2 e^(-s/tau).
TEST(UnderwaterSensorErrors, GaussMarkovStaysStationaryAndDecorrelatesWithTau) {
  const SensorErrors errors = test_sensor_errors();
  const UnderwaterSensorErrorProcess process(Eigen::Matrix3d::Identity() * 0.01, false, errors);
  const Attitude a;
  const State<11> x = State<11>::Zero();
  Covariance<11> P = Covariance<11>::Zero();
  for (int i = 0; i < 5; ++i) {
    P(6 + i, 6 + i) = std::pow(errors.terms[static_cast<std::size_t>(i)].sigma, 2);
  }
  // Cross-covariance of the errors now with the errors after the steps: Phi P.
  Jacobian<11, 11> Phi = Jacobian<11, 11>::Identity();
  const double steps[] = {0.01, 0.2, 0.05, 1.3, 0.004};
  double elapsed = 0.0;
  for (const double dt : steps) {
    const Jacobian<11, 11> F = process.F(x, a, dt);
    P = F * P * F.transpose() + process.Q(x, a, dt);
    Phi = F * Phi;
    elapsed += dt;
  }
  for (int i = 0; i < 5; ++i) {
    const GaussMarkov& t = errors.terms[static_cast<std::size_t>(i)];
    EXPECT_NEAR(P(6 + i, 6 + i), t.sigma * t.sigma, 1e-15) << i;
    EXPECT_NEAR(Phi(6 + i, 6 + i), std::exp(-elapsed / t.tau), 1e-14) << i;
  }
  EXPECT_TRUE(errors.valid());
  SensorErrors none;
  EXPECT_FALSE(none.valid());  // zero sigma: a state without variance
  EXPECT_FALSE(errors.valid(8));  // the attitude terms are unset
  EXPECT_TRUE(test_attitude_errors().valid(8));
}

TEST(UnderwaterMeasurements, NonAdditiveTestModelJacobiansMatchNumeric) {
  const filter::test::LinearCvNoiseInput m;
  const State<4> x(1, 2, 3, 4);
  const filter::test::LinearCv::Input u;
  const double dt = 0.3;
  const auto fw = [&](const Vector<2>& w) -> Vector<4> { return m.f(x, u, w, dt); };
  expect_close(m.G(x, u, dt), numeric_jacobian<4, 2>(fw, Vector<2>::Zero()));
}

TEST(MeasurementNoise, FixedLinearAndQuadraticKeepCorrelation) {
  Covariance<2> R0;
  R0 << 0.04, 0.012, 0.012, 0.09;  // sigma0 = (0.2, 0.3), rho = 0.2
  const Vector<2> k(0.01, 0.02);
  const auto fixed = filter::MeasurementNoise<2>::fixed(R0);
  const auto lin = filter::MeasurementNoise<2>::linear(R0, k);
  const auto quad = filter::MeasurementNoise<2>::quadratic(R0, k);
  EXPECT_TRUE(fixed.covariance(100.0) == R0);
  EXPECT_TRUE(lin.covariance(0.0).isApprox(R0));
  const double d = 50.0;
  const Covariance<2> Rl = lin.covariance(d);
  EXPECT_NEAR(std::sqrt(Rl(0, 0)), 0.2 + 0.01 * d, 1e-12);
  EXPECT_NEAR(std::sqrt(Rl(1, 1)), 0.3 + 0.02 * d, 1e-12);
  EXPECT_NEAR(Rl(0, 1) / std::sqrt(Rl(0, 0) * Rl(1, 1)), 0.2, 1e-12);
  const Covariance<2> Rq = quad.covariance(-d);  // |d|
  EXPECT_NEAR(Rq(0, 0), 0.04 + std::pow(0.01 * d, 2), 1e-12);
  EXPECT_NEAR(Rq(1, 1), 0.09 + std::pow(0.02 * d, 2), 1e-12);
  EXPECT_NEAR(Rq(0, 1) / std::sqrt(Rq(0, 0) * Rq(1, 1)), 0.2, 1e-12);
  EXPECT_TRUE(Rq == Rq.transpose());
}

TEST(MeasurementNoise, UsesTheModelsPredictedRange) {
  const RangeToBeacon beacon(Eigen::Vector3d(0, 0, 0));
  const auto noise = filter::MeasurementNoise<1>::linear(Covariance<1>(0.01), Vector<1>(0.001));
  State<6> x = State<6>::Zero();
  x.head<3>() = Eigen::Vector3d(300, 400, 0);  // 500 m away
  EXPECT_NEAR(std::sqrt(noise.covariance_for(beacon, x)(0, 0)), 0.1 + 0.5, 1e-12);
  // A model without distance(): d = 0.
  EXPECT_NEAR(filter::MeasurementNoise<1>::linear(Covariance<1>(0.04), Vector<1>(1.0))
                  .covariance_for(Depth{}, x)(0, 0),
              0.04, 1e-15);
  static_assert(filter::has_distance_v<RangeToBeacon> && !filter::has_distance_v<Depth>);
}

TEST(MeasurementNoise, InvalidConfigurationThrows) {
  Covariance<2> bad;
  bad << 1.0, 2.0, 2.0, 1.0;
  EXPECT_THROW(filter::MeasurementNoise<2>::fixed(bad), std::invalid_argument);
  EXPECT_THROW(filter::MeasurementNoise<2>::linear(Covariance<2>::Identity(), Vector<2>(-1, 0)),
               std::invalid_argument);
  Covariance<2> asym = Covariance<2>::Identity();
  asym(0, 1) = 0.1;
  EXPECT_THROW(filter::MeasurementNoise<2>::fixed(asym), std::invalid_argument);
}

std::vector<BeaconRange> ranges_to(const Eigen::Vector3d& p, double sigma, Gaussian* g) {
  std::vector<BeaconRange> out;
  for (const Eigen::Vector3d& b : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(200, 0, 1),
                                  Eigen::Vector3d(0, 200, 2), Eigen::Vector3d(200, 200, 0)}) {
    out.push_back({b, (p - b).norm() + (g ? sigma * g->normal() : 0.0), sigma});
  }
  return out;
}

TEST(Trilateration, ExactRangesGiveTheExactPosition) {
  const Eigen::Vector3d p(60.0, 130.0, 25.0);
  const auto res = trilaterate(ranges_to(p, 0.1, nullptr), p.z(), 0.2);
  ASSERT_TRUE(res.ok()) << to_string(res.status);
  EXPECT_LT((res.position - p).norm(), 1e-8);
  EXPECT_NEAR(std::sqrt(res.covariance(2, 2)), 0.2, 0.05);  // depth dominated by the sensor
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(res.covariance).info(), Eigen::Success);
}

// Seeded Monte Carlo: the reported covariance describes the actual error. 200 trials; the
// normalised squared error is chi-square(3) with mean 3 and variance 6, so the sample mean
// has standard deviation sqrt(6/200) = 0.17: accept 3 +- 0.7 (about 4 sigma).
TEST(Trilateration, CovarianceMatchesMonteCarloError) {
  Gaussian g(5);
  const Eigen::Vector3d p(60.0, 130.0, 25.0);
  double sum = 0.0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    const auto res = trilaterate(ranges_to(p, 0.1, &g), p.z() + 0.2 * g.normal(), 0.2);
    ASSERT_TRUE(res.ok());
    const Eigen::Vector3d e = res.position - p;
    sum += e.dot(res.covariance.llt().solve(e));
  }
  EXPECT_NEAR(sum / trials, 3.0, 0.7);
}

TEST(Trilateration, FailuresAreClear) {
  const Eigen::Vector3d p(60.0, 130.0, 25.0);
  auto three = ranges_to(p, 0.1, nullptr);
  three.pop_back();
  EXPECT_TRUE(trilaterate(three, p.z(), 0.2).ok());
  three.pop_back();
  EXPECT_EQ(trilaterate(three, p.z(), 0.2).status, TrilaterationStatus::TooFewRanges);

  std::vector<BeaconRange> collinear;
  for (double x : {0.0, 100.0, 200.0}) {
    const Eigen::Vector3d b(x, 0.0, 0.0);
    collinear.push_back({b, (p - b).norm(), 0.1});
  }
  EXPECT_EQ(trilaterate(collinear, p.z(), 0.2).status, TrilaterationStatus::DegenerateGeometry);

  auto bad = ranges_to(p, 0.1, nullptr);
  bad[1].range = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(trilaterate(bad, p.z(), 0.2).status, TrilaterationStatus::InvalidInput);
  EXPECT_EQ(trilaterate(ranges_to(p, 0.1, nullptr), p.z(), 0.0).status,
            TrilaterationStatus::InvalidInput);
}

}  // namespace
}  // namespace kfloc::models

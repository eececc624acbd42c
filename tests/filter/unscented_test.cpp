// Scaled unscented transform: weights and sigma points (FilterPy's Merwe semantics), failure
// reporting, angle wrapping and the circular mean.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "support.hpp"

namespace kfloc::filter {
namespace {

TEST(UnscentedTransform, MerweWeightsForN3Alpha1Beta2Kappa1) {
  const UnscentedTransform<3> ut(UnscentedParams{1.0, 2.0, 1.0});
  // lambda = 1 * (3 + 1) - 3 = 1, n + lambda = 4.
  EXPECT_DOUBLE_EQ(ut.lambda(), 1.0);
  EXPECT_DOUBLE_EQ(ut.gamma(), 2.0);
  EXPECT_DOUBLE_EQ(ut.mean_weights()[0], 0.25);
  EXPECT_DOUBLE_EQ(ut.covariance_weights()[0], 2.25);
  for (int i = 1; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(ut.mean_weights()[i], 0.125);
    EXPECT_DOUBLE_EQ(ut.covariance_weights()[i], 0.125);
  }
  EXPECT_NEAR(ut.mean_weights().sum(), 1.0, 1e-15);
}

TEST(UnscentedTransform, SigmaPointsAreMeanPlusMinusGammaCholeskyColumns) {
  const UnscentedTransform<3> ut(UnscentedParams{1.0, 2.0, 1.0});
  const Vector<3> x(1.0, -2.0, 0.5);
  Covariance<3> P;
  P << 4.0, 1.0, 0.5, 1.0, 2.0, -0.3, 0.5, -0.3, 1.0;
  SigmaPoints<3> chi;
  ASSERT_TRUE(ut.sigma_points(x, P, chi));
  const Covariance<3> L = P.llt().matrixL();
  EXPECT_TRUE(chi.col(0).isApprox(x));
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(chi.col(1 + i).isApprox(x + 2.0 * L.col(i), 1e-14));
    EXPECT_TRUE(chi.col(4 + i).isApprox(x - 2.0 * L.col(i), 1e-14));
  }
  // The points reproduce the mean and covariance they were drawn from.
  Vector<3> mean = chi * ut.mean_weights();
  Covariance<3> cov = Covariance<3>::Zero();
  for (int k = 0; k < 7; ++k) {
    cov += ut.covariance_weights()[k] * (chi.col(k) - x) * (chi.col(k) - x).transpose();
  }
  EXPECT_TRUE(mean.isApprox(x, 1e-14));
  EXPECT_TRUE(cov.isApprox(P, 1e-13));
}

TEST(UnscentedTransform, InvalidParametersAreConfigurationErrors) {
  EXPECT_THROW(UnscentedTransform<3>(UnscentedParams{0.0, 2.0, 0.0}), std::invalid_argument);
  // n + lambda = alpha^2 (n + kappa) = 0 for kappa = -n.
  EXPECT_THROW(UnscentedTransform<3>(UnscentedParams{1.0, 2.0, -3.0}), std::invalid_argument);
  EXPECT_THROW(UnscentedTransform<3>(UnscentedParams{NAN, 2.0, 0.0}), std::invalid_argument);
}

TEST(UnscentedTransform, NonPositiveDefiniteCovarianceIsReportedNotAsserted) {
  const UnscentedTransform<2> ut;
  SigmaPoints<2> chi;
  Covariance<2> P;
  P << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  EXPECT_FALSE(ut.sigma_points(Vector<2>(0, 0), P, chi));
  P << 1.0, 0.0, 0.0, NAN;
  EXPECT_FALSE(ut.sigma_points(Vector<2>(0, 0), P, chi));
}

TEST(Angles, WrapToHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_angle(-3.0 * kPi / 2.0), kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_angle(7.0 * kPi + 0.25), -kPi + 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(0.3), 0.3);
}

TEST(Angles, ResidualsWrapOnlyAngleComponents) {
  using test::Heading;
  const State<2> a(kPi - 0.1, 10.0);
  const State<2> b(-kPi + 0.1, 3.0);
  const State<2> d = Heading::residual(a, b);
  EXPECT_NEAR(d[0], -0.2, 1e-12);  // across the cut, not 2 pi - 0.2
  EXPECT_DOUBLE_EQ(d[1], 7.0);     // not an angle: plain difference
  EXPECT_NEAR(test::Compass::residual(Vector<1>(-kPi + 0.05), Vector<1>(kPi - 0.05))[0], 0.1,
              1e-12);
  EXPECT_NEAR(Heading::normalize(State<2>(2 * kPi + 0.5, 2 * kPi + 0.5))[0], 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(Heading::normalize(State<2>(0.0, 2 * kPi + 0.5))[1], 2 * kPi + 0.5);
  static_assert(Heading::is_angle(0) && !Heading::is_angle(1));
}

TEST(Angles, CircularMeanAcrossTheCut) {
  using test::Heading;
  // Points straddling +-pi: the arithmetic mean would be near 0, the circular one is pi.
  Eigen::Matrix<double, 2, 3> pts;
  pts << kPi - 0.2, -kPi + 0.2, kPi, 1.0, 2.0, 3.0;
  const Eigen::Vector3d w(0.25, 0.25, 0.5);
  const State<2> m = weighted_mean<Heading>(pts, w);
  EXPECT_NEAR(std::abs(m[0]), kPi, 1e-12);
  EXPECT_DOUBLE_EQ(m[1], 0.25 * 1.0 + 0.25 * 2.0 + 0.5 * 3.0);
  // Asymmetric: mean of pi - 0.1 and -pi + 0.3 (= pi + 0.3) is pi + 0.1 -> -pi + 0.1.
  Eigen::Matrix<double, 2, 2> two;
  two << kPi - 0.1, -kPi + 0.3, 0.0, 0.0;
  EXPECT_NEAR(weighted_mean<Heading>(two, Eigen::Vector2d(0.5, 0.5))[0], -kPi + 0.1, 1e-12);
}

}  // namespace
}  // namespace kfloc::filter
